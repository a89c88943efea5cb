// star-kinematics' answers and star-deploy's options (issue 24, point 11): answers that are lost
// are no success, stdin that cannot be read and an empty --csv are errors, batch ik honours
// --seed, tiny numbers are numbers, and every numeric option is read as its property would be.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include "Programs.hpp"

namespace {

using startest::answers;
using startest::deploy;
using startest::kGoal;
using startest::kinematics;
using startest::kReady;
using startest::ProgramRun;
using startest::readFile;
using startest::runProgram;
using startest::scratch;
using startest::soleError;
using startest::words;
using ::testing::HasSubstr;

const std::string kFk = std::string(STAR_KINEMATICS_BIN) + " --log-level warn fk ";

// A shell line, for what the test harness's redirections cannot do.
ProgramRun shell(const std::string& line) { return runProgram({"/bin/sh", "-c", line}); }

TEST(LostAnswers, StdoutClosedFullOrABrokenPipeIsAnError) {
  for (const std::string redirect : {">&-", ">/dev/full"}) {
    ProgramRun r = shell("exec " + kFk + "0 0 0 0 0 0 " + redirect);
    EXPECT_EQ(r.code, 3) << redirect << "\n" << r.all();
    EXPECT_THAT(r.err, HasSubstr("star-kinematics: the answers could not be written on stdout"));
  }
  // A reader that leaves after the first byte, SIGPIPE ignored: writes fail with EPIPE.
  const std::string code = scratch("code");
  ProgramRun r = shell("trap '' PIPE; yes '0 0 0 0 0 0' | head -n 100000 | { " + kFk +
                       "-; echo $? > " + code + "; } | head -c 1 > /dev/null");
  EXPECT_EQ(readFile(code), "3\n") << r.all();
  EXPECT_THAT(r.err, HasSubstr("the answers could not be written on stdout"));
  // Written whole, the same requests are a success.
  ProgramRun ok = shell("yes '0 0 0 0 0 0' | head -n 1000 | " + kFk + "- > /dev/null");
  EXPECT_EQ(ok.code, 0) << ok.all();
}

TEST(StdinNotReadable, AFolderIsAnErrorNotZeroAnswers) {
  ProgramRun r = shell("exec " + kFk + "- < /");
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_THAT(soleError(r), HasSubstr("cannot read requests from stdin: Is a directory"));
  EXPECT_THAT(r.err, HasSubstr("cannot read requests from stdin"));
  ProgramRun empty = shell("exec " + kFk + "- < /dev/null");  // no requests: no answers
  EXPECT_EQ(empty.code, 0) << empty.all();
  EXPECT_EQ(empty.out, "");
}

TEST(EmptyCsv, IsAUsageError) {
  std::vector<std::string> args{"line", "--from"};
  for (const auto& w : words(kReady)) args.push_back(w);
  args.push_back("--to");
  for (const auto& w : words(kGoal)) args.push_back(w);
  args.insert(args.end(), {"--csv", ""});
  ProgramRun r = kinematics(args);
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_THAT(soleError(r), HasSubstr("--csv: the file name is empty"));
  EXPECT_THAT(r.err, HasSubstr("--csv: the file name is empty"));
}

// A FIFO as --csv would block the open until a reader came; a device is written.
TEST(CsvFifo, IsRefusedAndADeviceIsWritten) {
  std::vector<std::string> args{"line", "--from"};
  for (const auto& w : words(kReady)) args.push_back(w);
  args.push_back("--to");
  for (const auto& w : words(kGoal)) args.push_back(w);
  const std::string fifo = scratch("csv");
  unlink(fifo.c_str());
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  std::vector<std::string> toFifo = args;
  toFifo.insert(toFifo.end(), {"--csv", fifo});
  ProgramRun r = kinematics(toFifo);
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_THAT(soleError(r), HasSubstr("--csv: " + fifo + " is a FIFO, not a regular file"));
  args.insert(args.end(), {"--csv", "/dev/null"});
  ProgramRun device = kinematics(args);
  EXPECT_EQ(device.code, 0) << device.all();
}

// From the zero seed NR_JL does not reach kGoal; from --seed (the ready pose) it does.
TEST(BatchIk, HonoursSeed) {
  ProgramRun zero = kinematics({"ik", "-"}, kGoal + "\n");
  EXPECT_EQ(zero.code, 1) << zero.all();
  std::vector<std::string> args{"ik", "-", "--seed"};
  for (const auto& w : words(kReady)) args.push_back(w);
  ProgramRun seeded = kinematics(args, kGoal + "\n" + kGoal + " " + kReady + "\n");
  EXPECT_EQ(seeded.code, 0) << seeded.all();
  const auto a = answers(seeded);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_TRUE(a[0].contains("joints")) << seeded.out;
  EXPECT_EQ(a[0]["joints"], a[1]["joints"]);
  args.push_back("0");  // seven values for six joints
  ProgramRun wrong = kinematics(args, kGoal + "\n");
  EXPECT_EQ(wrong.code, 2) << wrong.all();
  EXPECT_THAT(soleError(wrong), HasSubstr("--seed: 7 joint values for a 6-joint arm"));
}

// Subnormal doubles down to the smallest (4.9e-324) are numbers; what rounds to 0 is too small.
TEST(TinyNumbers, SubnormalsAreNumbersAndUnderflowIsTooSmall) {
  for (const char* tiny : {"1e-310", "4.9e-324", "2.2250738585072014e-308"}) {
    ProgramRun r = kinematics({"fk", tiny, "0", "0", "0", "0", "0"});
    EXPECT_EQ(r.code, 0) << tiny << "\n" << r.all();
  }
  ProgramRun r = kinematics({"fk", "2e-324", "0", "0", "0", "0", "0"});
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_THAT(soleError(r), HasSubstr("'2e-324' is too small for a double (it rounds to 0)"));
  // The options read numbers alike (CLI11 made 1e-400 a 0 without a word).
  std::vector<std::string> line{"line", "--from"};
  for (const auto& w : words(kReady)) line.push_back(w);
  line.back() = "1e-400";
  line.push_back("--to");
  for (const auto& w : words(kGoal)) line.push_back(w);
  ProgramRun option = kinematics(line);
  EXPECT_EQ(option.code, 2) << option.all();
  EXPECT_THAT(soleError(option), HasSubstr("--from: '1e-400' is too small for a double"));
  line[line.size() - 8] = "1e-310";  // the last joint of --from, a subnormal
  ProgramRun subnormal = kinematics(line);
  EXPECT_EQ(subnormal.code, 0) << subnormal.all();
}

TEST(NumericOptions, NonFiniteSeedIsAUsageError) {
  std::vector<std::string> args{"ik"};
  for (const auto& w : words(kGoal)) args.push_back(w);
  args.insert(args.end(), {"--seed", "nan", "0.3", "1.3", "0", "1.5415927", "0"});
  ProgramRun r = kinematics(args);
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_THAT(soleError(r), HasSubstr("--seed: 'nan' is not a finite number"));
}

TEST(NumericOptions, StarDeployStopTimeoutIsReadAsAPropertyWouldBe) {
  const std::string sim = STAR_SOURCE_DIR "/cfg/deployments/prob3_sim.xml";
  for (const std::string bad : {"nan", "inf", "0", "-1", "0.0009", "3600.1"}) {
    ProgramRun r = deploy({sim, "--clock", "simulated", "--stop-timeout", bad});
    EXPECT_EQ(r.code, 2) << bad << "\n" << r.all();
    EXPECT_THAT(r.all(), HasSubstr("--stop-timeout")) << bad;
    startest::expectNothingMoved(r);
  }
  // Just inside: taken. With 1 ms a thread on a loaded machine may not have ended in time, so
  // that run may end "timeout" (exit 3): what counts is that the option was accepted and the
  // run ended with its result line.
  ProgramRun shortest = deploy({sim, "--clock", "simulated", "--stop-timeout", "0.001"});
  EXPECT_TRUE(shortest.code == 0 || shortest.code == 3) << shortest.all();
  EXPECT_THAT(shortest.out, HasSubstr("\"goal_reached\":true")) << shortest.all();
  ProgramRun longest = deploy({sim, "--clock", "simulated", "--stop-timeout", "3600"});
  EXPECT_EQ(longest.code, 0) << longest.all();
  EXPECT_THAT(longest.out, HasSubstr("\"result\":\"done\""));
}

}  // namespace
