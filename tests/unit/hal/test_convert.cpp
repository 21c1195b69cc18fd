// The HAL-to-wire conversions (hal/dds/convert.hpp) where a message object is reused from one
// publish to the next, as the DDS board does: a text that gets shorter, down to empty, must not
// keep the tail of the previous one (Fast DDS's fixed_string::assign writes no terminator).
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "hal/dds/convert.hpp"

namespace bcnav::hal::dds {
namespace {

void set_text(std::array<char, 128>& field, const char* text) {
  field.fill('\0');
  std::strncpy(field.data(), text, field.size() - 1);
}

TEST(Convert, AShorterStatusTextReplacesTheLongerOneOfTheReusedMessage) {
  msg::ControllerStatus m;
  StatusData s;
  s.failsafe_active = true;
  set_text(s.failsafe_reason, "link: never connected (+3 more)");
  to_wire(s, m);
  EXPECT_STREQ(m.failsafe_reason().c_str(), "link: never connected (+3 more)");

  s.failsafe_active = false;
  set_text(s.failsafe_reason, "");
  to_wire(s, m);
  EXPECT_STREQ(m.failsafe_reason().c_str(), "");
  EXPECT_EQ(m.failsafe_reason().size(), 0u);

  set_text(s.failsafe_reason, "camera: stale");
  to_wire(s, m);
  EXPECT_STREQ(m.failsafe_reason().c_str(), "camera: stale");
}

TEST(Convert, AStatusTextThatFillsItsFieldIsSentWhole) {
  msg::ControllerStatus m;
  StatusData s;
  s.failsafe_reason.fill('x');  // no terminator: all 128 characters are the text
  to_wire(s, m);
  EXPECT_EQ(std::string(m.failsafe_reason().c_str()), std::string(128, 'x'));
}

}  // namespace
}  // namespace bcnav::hal::dds
