#include "common/process/flags.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "common/process/exit_codes.h"

namespace swarm {
namespace {

// argv for Parse: owns the strings, argv[0] is the program.
class Argv {
 public:
  explicit Argv(const std::vector<std::string>& args) {
    strings_.reserve(args.size() + 1);
    strings_.emplace_back("prog");
    for (const std::string& arg : args) strings_.push_back(arg);
    for (std::string& text : strings_) pointers_.push_back(text.data());
  }
  int argc() const { return static_cast<int>(pointers_.size()); }
  char** argv() { return pointers_.data(); }

 private:
  std::vector<std::string> strings_;
  std::vector<char*> pointers_;
};

struct Values {
  std::string scenario = "paper";
  std::string out;
  int robots = 3;
  uint64_t seed = 7;
  double rate = 1.5;
  bool quiet = false;
};

class FlagSetTest : public ::testing::Test {
 protected:
  FlagSetTest() {
    flags_.Add("--scenario", &values_.scenario, "scenario name");
    flags_.Add("--out", &values_.out, "run folder");
    flags_.Add("--robots", &values_.robots, "number of robots");
    flags_.Add("--seed", &values_.seed, "experiment seed");
    flags_.Add("--rate", &values_.rate, "rate factor");
    flags_.Add("--quiet", &values_.quiet, "print less");
  }
  FlagSet::Outcome Parse(const std::vector<std::string>& args) {
    Argv argv(args);
    return flags_.Parse(argv.argc(), argv.argv());
  }

  Values values_;
  FlagSet flags_{"prog", "Does a thing."};
};

TEST_F(FlagSetTest, HelpListsEveryFlagWithItsDefault) {
  EXPECT_EQ(Parse({"--help"}), FlagSet::Outcome::kHelp);
  const std::string help = flags_.Help();
  EXPECT_NE(help.find("Does a thing."), std::string::npos) << help;
  EXPECT_NE(help.find("prog"), std::string::npos) << help;
  for (const char* expected :
       {"--scenario", "scenario name (default: paper)", "--out", "run folder (default: \"\")",
        "--robots", "(default: 3)", "--seed", "(default: 7)", "--rate", "(default: 1.5)",
        "--quiet", "print less (default: off)", "--help"}) {
    EXPECT_NE(help.find(expected), std::string::npos) << expected << " in\n" << help;
  }
}

TEST_F(FlagSetTest, ValuesBySpaceOrEquals) {
  ASSERT_EQ(Parse({"--scenario", "swarm", "--robots=12", "--seed", "42", "--rate=0.25",
                   "--quiet"}),
            FlagSet::Outcome::kOk)
      << flags_.error();
  EXPECT_EQ(values_.scenario, "swarm");
  EXPECT_EQ(values_.robots, 12);
  EXPECT_EQ(values_.seed, 42U);
  EXPECT_DOUBLE_EQ(values_.rate, 0.25);
  EXPECT_TRUE(values_.quiet);
}

TEST_F(FlagSetTest, AnEmptyValueIsAValue) {
  values_.out = "x";
  ASSERT_EQ(Parse({"--out", ""}), FlagSet::Outcome::kOk) << flags_.error();
  EXPECT_EQ(values_.out, "");
  values_.out = "x";
  ASSERT_EQ(Parse({"--out=", "--scenario="}), FlagSet::Outcome::kOk) << flags_.error();
  EXPECT_EQ(values_.out, "");
  EXPECT_EQ(values_.scenario, "");
  EXPECT_EQ(Parse({"--robots="}), FlagSet::Outcome::kError);  // empty is not a number
}

TEST_F(FlagSetTest, NegativeNumbersAreValues) {
  ASSERT_EQ(Parse({"--robots", "-2", "--rate", "-0.5"}), FlagSet::Outcome::kOk) << flags_.error();
  EXPECT_EQ(values_.robots, -2);
  EXPECT_DOUBLE_EQ(values_.rate, -0.5);
}

TEST_F(FlagSetTest, UntouchedFlagsKeepTheirDefaultsAndWasSetTellsThemApart) {
  ASSERT_EQ(Parse({"--robots", "3"}), FlagSet::Outcome::kOk) << flags_.error();
  EXPECT_TRUE(flags_.WasSet("--robots"));  // set, even to the default value
  EXPECT_FALSE(flags_.WasSet("--seed"));
  EXPECT_FALSE(flags_.WasSet("--no-such-flag"));
  EXPECT_EQ(values_.scenario, "paper");
  EXPECT_EQ(values_.seed, 7U);
}

TEST_F(FlagSetTest, TheLastOfARepeatedFlagWins) {
  ASSERT_EQ(Parse({"--robots", "4", "--robots", "9"}), FlagSet::Outcome::kOk) << flags_.error();
  EXPECT_EQ(values_.robots, 9);
}

TEST_F(FlagSetTest, NumbersAreDecimalWholeAndFinite) {
  ASSERT_EQ(Parse({"--robots", "010", "--seed", "0012"}), FlagSet::Outcome::kOk)
      << flags_.error();
  EXPECT_EQ(values_.robots, 10);  // not octal
  EXPECT_EQ(values_.seed, 12U);
  for (const auto& [flag, value] :
       std::vector<std::pair<std::string, std::string>>{{"--robots", "1.5"},
                                                        {"--robots", "0x10"},
                                                        {"--robots", "3 "},
                                                        {"--robots", "99999999999"},
                                                        {"--seed", "-1"},
                                                        {"--seed", "abc"},
                                                        {"--rate", "nan"},
                                                        {"--rate", "inf"},
                                                        {"--rate", "1e999"},
                                                        {"--rate", ""}}) {
    EXPECT_EQ(Parse({flag, value}), FlagSet::Outcome::kError) << flag << " " << value;
    EXPECT_NE(flags_.error().find(flag), std::string::npos) << flags_.error();
  }
}

TEST_F(FlagSetTest, BadFlagsGiveOneLineNamingTheFlag) {
  const std::vector<std::vector<std::string>> cases = {
      {"--bogus", "1"}, {"--scenario"}, {"stray"}, {"--robots", "many"}};
  for (const auto& args : cases) {
    EXPECT_EQ(Parse(args), FlagSet::Outcome::kError) << args[0];
    const std::string& error = flags_.error();
    EXPECT_EQ(error.rfind("prog: ", 0), 0U) << error;
    EXPECT_NE(error.find(args[0]), std::string::npos) << error;
    EXPECT_EQ(std::count(error.begin(), error.end(), '\n'), 0) << error;
  }
  ASSERT_EQ(Parse({"--quiet", "--bogus", "1", "--also-bogus"}), FlagSet::Outcome::kError);
  EXPECT_NE(flags_.error().find("unknown flag '--bogus'"), std::string::npos) << flags_.error();
  ASSERT_EQ(Parse({"--robots", "many"}), FlagSet::Outcome::kError);
  EXPECT_NE(flags_.error().find("--robots: invalid value 'many'"), std::string::npos)
      << flags_.error();
}

TEST_F(FlagSetTest, ParseOrExitCodeGivesTwoOnABadFlagAndZeroAfterHelp) {
  Argv bad(std::vector<std::string>{"--bogus"});
  testing::internal::CaptureStderr();
  EXPECT_EQ(flags_.ParseOrExitCode(bad.argc(), bad.argv()), kExitBadInput);
  const std::string stderr_text = testing::internal::GetCapturedStderr();
  EXPECT_NE(stderr_text.find("--bogus"), std::string::npos) << stderr_text;
  EXPECT_EQ(std::count(stderr_text.begin(), stderr_text.end(), '\n'), 1) << stderr_text;

  Argv help(std::vector<std::string>{"--help"});
  testing::internal::CaptureStdout();
  EXPECT_EQ(flags_.ParseOrExitCode(help.argc(), help.argv()), kExitOk);
  EXPECT_NE(testing::internal::GetCapturedStdout().find("--scenario"), std::string::npos);

  Argv good(std::vector<std::string>{"--quiet"});
  EXPECT_EQ(flags_.ParseOrExitCode(good.argc(), good.argv()), std::nullopt);
}

TEST(FlagSet, SkipsALeadingCommand) {
  int jobs = 1;
  FlagSet flags("swarm sweep", "Sweeps.");
  flags.Add("--jobs", &jobs, "cells at once");
  Argv argv(std::vector<std::string>{"sweep", "--jobs", "4"});
  ASSERT_EQ(flags.Parse(argv.argc(), argv.argv(), 2), FlagSet::Outcome::kOk) << flags.error();
  EXPECT_EQ(jobs, 4);
}

TEST(FlagSet, ASwitchDefaultingOnShowsIt) {
  bool record = true;
  FlagSet flags("prog", "x");
  flags.Add("--record", &record, "write the recording");
  EXPECT_NE(flags.Help().find("write the recording (default: on)"), std::string::npos)
      << flags.Help();
}

}  // namespace
}  // namespace swarm
