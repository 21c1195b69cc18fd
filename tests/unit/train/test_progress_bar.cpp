// The progress line's text (the terminal redraw itself is not testable here): bar, counts,
// loss and the time left in a readable form.
#include <gtest/gtest.h>

#include <cmath>

#include "tools/train/progress_bar.hpp"

namespace bcnav::tools::train {
namespace {

TEST(ProgressBar, LineShowsEpochUpdatesLossAndEta) {
  EXPECT_EQ(ProgressBar::line(2, 10, 50, 100, 0.04123, 65.0, 10),
            "epoch 2/10 [#####.....] 50/100 loss 0.0412 ETA 1m05s");
  EXPECT_EQ(ProgressBar::line(1, 1, 0, 8, 0.5, NAN, 4), "epoch 1/1 [....] 0/8 loss 0.5000 ETA ?");
  EXPECT_EQ(ProgressBar::line(3, 3, 8, 8, 0.0, 0.0, 4), "epoch 3/3 [####] 8/8 loss 0.0000 ETA 0s");
}

TEST(ProgressBar, DurationsReadAsSecondsMinutesHours) {
  EXPECT_EQ(format_duration(7.4), "7s");
  EXPECT_EQ(format_duration(65), "1m05s");
  EXPECT_EQ(format_duration(3725), "1h02m");
  EXPECT_EQ(format_duration(-1), "?");
  EXPECT_EQ(format_duration(INFINITY), "?");
}

}  // namespace
}  // namespace bcnav::tools::train
