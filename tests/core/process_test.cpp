#include "core/process.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "core/error.h"

namespace gso {
namespace {

TEST(Process, CollectsBothStreamsOfAnyLengthAndTheExitStatus) {
  // More than a pipe holds on each stream, so a reader that drained one stream at a time would deadlock.
  const ProcessResult r = runProcess(
      {"sh", "-c", "head -c 300000 /dev/zero | tr '\\0' a; head -c 200000 /dev/zero | tr '\\0' b >&2; exit 3"});
  EXPECT_EQ(r.exit_status, 3);
  EXPECT_EQ(r.out, std::string(300000, 'a'));
  EXPECT_EQ(r.err, std::string(200000, 'b'));
  EXPECT_EQ(runProcess({"sh", "-c", "kill -TERM $$"}).exit_status, 128 + 15);
  EXPECT_EQ(runProcess({"cat"}).out, "") << "stdin is /dev/null, not gso's";
}

// Arguments reach the program as they are: nothing is a shell word.
TEST(Process, ArgumentsAreNeverShellSyntax) {
  const ProcessResult r = runProcess({"printf", "%s|", "a b", "'; touch /tmp/gso_pwned; '", "$(id)"});
  EXPECT_EQ(r.out, "a b|'; touch /tmp/gso_pwned; '|$(id)|");
  EXPECT_EQ(shellQuote("it's $x"), "'it'\\''s $x'");
}

TEST(Process, AMissingProgramIsNamed) {
  try {
    runProcess({"gso-no-such-program"});
    ADD_FAILURE() << "started a program that does not exist";
  } catch (const UserError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot start 'gso-no-such-program': No such file or directory");
  }
  EXPECT_EQ(findOnPath("gso-no-such-program"), "");
  EXPECT_EQ(findOnPath("sh").substr(findOnPath("sh").size() - 3), "/sh");
}

}  // namespace
}  // namespace gso
