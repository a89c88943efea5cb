// star-kinematics: a kinematics plugin from the command line, one JSON object per answer.
//   star-kinematics [--plugin NAME] [--cfg FILE] fk Q... | fk -
//   star-kinematics [--plugin NAME] [--cfg FILE] ik X Y Z ROLL PITCH YAW [--seed Q...] | ik -
//   star-kinematics [--plugin NAME] [--cfg FILE] line --from Q... --to X Y Z R P Y [--csv FILE]
//   star-kinematics [--collision-cfg FILE | --no-collision] [--scene FILE] check Q...
// Q...: one value per joint of the plugin's chain (rad).
// A cfg file's plugin= attribute names the plugin (a --plugin naming another is refused);
// without --cfg, cfg/plugins/NAME.xml on STAR_CFG_PATH (a warning when there is none).
// --log-level (default info) for the plugins' log lines on stderr.
// ik and line refuse answers that collide (the collision plugin fcl_collision, its shipped cfg
// on the kinematics plugin's own Urdf, BaseLink and TipLink; --no-collision: none, warned);
// ik --all lists every in-limit branch with its collision flag.
// Exit codes: 0 success, 1 a computation failed, 2 usage or set-up error, 3 answers lost.
#include <iostream>

#include "KinematicsCli.hpp"

int main(int argc, char** argv) {
  return star::tools::runKinematicsCli(argc, argv, std::cin, std::cout, std::cerr);
}
