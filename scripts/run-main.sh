#!/usr/bin/env bash
# The main job: set up, then move the simulated P-Rob 3's tool along a straight line.
# Extra arguments go to star-deploy (e.g. --clock simulated, --set ToolInput.ToolEnd="...").
exec bash "$(dirname "${BASH_SOURCE[0]}")/run-deployment.sh" cfg/deployments/prob3_sim.xml "$@"
