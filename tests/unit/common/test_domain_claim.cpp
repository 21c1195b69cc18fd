// tools/common's claim_domain: claims in one process get different domains, the search starts
// where asked and wraps, a fully taken range is a clear error, a claim lasts as long as its
// process (even one killed with SIGKILL), and bad ranges are refused. Each test uses domains
// of its own above the experiment's and the tests' ranges, so that they never meet a real
// claim (and ctest may run them side by side).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <stdexcept>
#include <string>

#include "tests/unit/common/fork_helper.hpp"
#include "tools/common/domain_claim.hpp"

namespace bcnav::tools {
namespace {

TEST(DomainClaim, TheRangesOfTheExperimentAndTheTestsDoNotOverlap) {
  EXPECT_LE(kExperimentDomains.first, kExperimentDomains.last);
  EXPECT_LT(kExperimentDomains.last, kTestDomains.first);
  EXPECT_LE(kTestDomains.last, 232);
}

TEST(DomainClaim, TwoClaimsInOneProcessGetDifferentDomains) {
  const DomainRange range{200, 209};
  const int a = claim_domain(range);
  const int b = claim_domain(range);
  EXPECT_NE(a, b);
  for (int d : {a, b}) {
    EXPECT_GE(d, range.first);
    EXPECT_LE(d, range.last);
  }
}

TEST(DomainClaim, SearchesFromTheStartAndWraps) {
  const DomainRange range{210, 212};
  EXPECT_EQ(claim_domain(range, 212), 212);
  EXPECT_EQ(claim_domain(range, 212), 210);
  EXPECT_EQ(claim_domain(range, 212), 211);
}

TEST(DomainClaim, AFullyTakenRangeFailsNamingTheRange) {
  const DomainRange range{213, 214};
  claim_domain(range);
  claim_domain(range);
  try {
    claim_domain(range);
    FAIL() << "a third domain out of two";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("no free DDS domain in 213..214"), std::string::npos) << what;
    EXPECT_NE(what.find("bcnav-domain-N.lock"), std::string::npos) << what;
  }
}

TEST(DomainClaim, IsHeldUntilTheClaimingProcessDiesEvenKilled) {
  const DomainRange range{215, 215};
  const test::Helper holder =
      test::fork_helper([&] { return claim_domain(range); }, test::AfterReport::kWaitForKill);
  ASSERT_EQ(holder.value, 215);
  EXPECT_THROW(claim_domain(range), std::runtime_error);
  kill(holder.pid, SIGKILL);
  ASSERT_EQ(waitpid(holder.pid, nullptr, 0), holder.pid);
  EXPECT_EQ(claim_domain(range), 215);
}

TEST(DomainClaim, RefusesRangesOutsideTheDdsDomainsAndAStartOutsideTheRange) {
  EXPECT_THROW(claim_domain({-1, 3}), std::invalid_argument);
  EXPECT_THROW(claim_domain({230, 233}), std::invalid_argument);
  EXPECT_THROW(claim_domain({220, 219}), std::invalid_argument);
  EXPECT_THROW(claim_domain({220, 221}, 222), std::invalid_argument);
}

}  // namespace
}  // namespace bcnav::tools
