// core/progress.h: the terminal progress line (issue 22, part 5).
#include "core/progress.h"

#include <gtest/gtest.h>

#include <limits>
#include <sstream>
#include <thread>
#include <vector>

namespace vfsd {
namespace {

ProgressSettings to(std::ostream& os, bool enabled) {
  ProgressSettings s;
  s.out = &os;
  s.enabled = enabled;
  s.delay_s = 0.0;
  s.interval_s = 0.0;
  return s;
}

TEST(Progress, DisabledWritesNothing) {
  std::ostringstream os;
  {
    ProgressReporter r(to(os, false));
    r.push("path lines", 10);
    r.advance(3);
    r.status("cell");
    r.draw();
    r.keep();
    EXPECT_EQ(r.done(), 3);
    r.pop();
  }
  EXPECT_EQ(os.str(), "");
}

TEST(Progress, DrawsCountPercentAndEtaAndErasesWhenTheOutermostPhaseCloses) {
  std::ostringstream os;
  ProgressReporter r(to(os, true));
  r.push("path lines", 10);
  r.advance(3);
  const std::string shown = os.str();
  EXPECT_EQ(shown.rfind("\r\033[K[path lines] 3/10 30% elapsed ", 0), 0u) << shown;
  EXPECT_NE(shown.find(", ETA "), std::string::npos) << shown;
  EXPECT_EQ(shown.find(", ETA ?"), std::string::npos) << "3 of 10 done: the ETA is known: " << shown;
  r.advance(7);
  r.pop();
  const std::string all = os.str();
  EXPECT_EQ(all.substr(all.size() - 4), "\r\033[K") << all;
  EXPECT_EQ(r.depth(), 0);
  r.clear();  // nothing shown any more: nothing written
  r.draw();   // no phase open: nothing drawn
  EXPECT_EQ(os.str(), all);
}

TEST(Progress, NestedPhasesCountIntoTheOuterFraction) {
  std::ostringstream os;
  ProgressReporter r(to(os, false));
  r.push("contact check", 4);
  r.advance(1);  // 1 of 4 samples
  r.push("path lines", 100);
  r.advance(50);  // half of the second sample
  EXPECT_NEAR(r.fraction(), (1 + 0.5) / 4, 1e-12);
  EXPECT_EQ(r.text().rfind("[contact check] 1/4 37% ", 0), 0u) << r.text();
  EXPECT_NE(r.text().find("  path lines 50%"), std::string::npos) << r.text();
  r.pop();
  EXPECT_EQ(r.depth(), 1);
  EXPECT_EQ(r.done(), 1);
  EXPECT_NEAR(r.fraction(), 0.25, 1e-12);
  r.advance(5);  // bisections past the planned count: clamped
  EXPECT_NEAR(r.fraction(), 1.0, 1e-12);
  r.pop();
  EXPECT_EQ(r.text(), "");
}

TEST(Progress, PhasesDeeperThanTheLimitAreBalanced) {
  std::ostringstream os;
  ProgressReporter r(to(os, false));
  for (int i = 0; i < ProgressReporter::kMaxDepth + 3; ++i) r.push(std::to_string(i), 2);
  EXPECT_EQ(r.depth(), ProgressReporter::kMaxDepth);
  for (int i = 0; i < 3; ++i) r.pop();
  EXPECT_EQ(r.depth(), ProgressReporter::kMaxDepth);
  for (int i = 0; i < ProgressReporter::kMaxDepth; ++i) r.pop();
  EXPECT_EQ(r.depth(), 0);
  r.pop();  // one pop too many: ignored
  EXPECT_EQ(r.depth(), 0);
}

TEST(Progress, DelayKeepsShortPhasesSilent) {
  std::ostringstream os;
  ProgressSettings s = to(os, true);
  s.delay_s = 3600.0;
  ProgressReporter r(s);
  r.push("field samples", 100);
  r.advance(50);
  r.draw();
  EXPECT_EQ(os.str(), "");
  EXPECT_EQ(r.text().rfind("[field samples] 50/100 50% ", 0), 0u) << r.text();
}

TEST(Progress, ConcurrentAdvancesAreAllCounted) {
  std::ostringstream os;
  ProgressReporter r(to(os, true));
  constexpr int kThreads = 4, kEach = 20000;
  r.push("threads", std::int64_t{kThreads} * kEach);
  std::vector<std::thread> ts;
  for (int t = 0; t < kThreads; ++t)
    ts.emplace_back([&] {
      for (int i = 0; i < kEach; ++i) r.advance(1);
    });
  for (auto& t : ts) t.join();
  EXPECT_EQ(r.done(), std::int64_t{kThreads} * kEach);
  EXPECT_NE(os.str().find("[threads] "), std::string::npos);
}

TEST(Progress, PhasesReachOnlyTheInstalledReporter) {
  std::ostringstream os;
  ProgressReporter r(to(os, false));
  {
    const ProgressPhase nobody("nobody", 5);  // none installed: no-ops
    progress_advance(5);
  }
  EXPECT_EQ(r.depth(), 0);
  {
    ProgressScope scope(r);
    const ProgressPhase outer("metrics", 2);
    {
      const ProgressPhase inner("path lines", 8);
      progress_advance(2);
      progress_advance(3);
      EXPECT_EQ(r.done(), 5);
      EXPECT_EQ(r.depth(), 2);
    }
    EXPECT_EQ(r.depth(), 1);
  }
  EXPECT_EQ(r.depth(), 0);
  progress_advance(1);  // the scope ended: uninstalled
  EXPECT_EQ(r.done(), 0);
}

TEST(Progress, FormatDuration) {
  EXPECT_EQ(format_duration(0.44), "0.4s");
  EXPECT_EQ(format_duration(12.0), "12.0s");
  EXPECT_EQ(format_duration(185.0), "3m05s");
  EXPECT_EQ(format_duration(7620.0), "2h07m");
  EXPECT_EQ(format_duration(-1.0), "?");
  EXPECT_EQ(format_duration(std::numeric_limits<double>::infinity()), "?");
}

}  // namespace
}  // namespace vfsd
