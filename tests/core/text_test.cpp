#include "core/text.hpp"

#include <gtest/gtest.h>

#include <string>

namespace falconry {
namespace {

// what a message quotes from outside reaches a terminal as text it shows,
// never as a command it obeys or a byte it cannot draw
TEST(Printable, ControlCharactersAndBytesThatAreNotUtf8AreEscapedAndTextIsKept) {
  EXPECT_EQ(printable("serial A1b2"), "serial A1b2");
  EXPECT_EQ(printable(std::string("a\0b", 3)), "a\\u0000b");
  EXPECT_EQ(printable("\x1b[2J\x7f"), "\\u001B[2J\\u007F");
  // C1's CSI, U+009B, is two bytes in UTF-8, escaped as one character
  EXPECT_EQ(printable("x\xc2\x9b" "2J"), "x\\u009B2J");
  // é, €, and a four-byte 𝄞 are text
  EXPECT_EQ(printable("\xc3\xa9 \xe2\x82\xac \xf0\x9d\x84\x9e"), "\xc3\xa9 \xe2\x82\xac \xf0\x9d\x84\x9e");
  // a lone continuation byte, a cut sequence, an overlong NUL, a surrogate, 0xff
  EXPECT_EQ(printable("\x80"), "\\x80");
  EXPECT_EQ(printable("\xe2\x82"), "\\xE2\\x82");
  EXPECT_EQ(printable("\xc0\x80"), "\\xC0\\x80");
  EXPECT_EQ(printable("\xed\xa0\x80"), "\\xED\\xA0\\x80");
  EXPECT_EQ(printable("/tmp/\xff"), "/tmp/\\xFF");
  // a right-to-left override would show "ab<RLO>c" as another serial
  EXPECT_EQ(printable("ab\xe2\x80\xae" "c"), "ab\\u202Ec");
  EXPECT_EQ(printable("\xe2\x81\xa6x"), "\\u2066x");
  EXPECT_EQ(printable("\xe2\x80\x94"), "\xe2\x80\x94") << "an em dash is text";
  // past 200 bytes the rest is counted
  EXPECT_EQ(printable(std::string(250, 'k')), std::string(200, 'k') + "... (50 bytes more)");
}

TEST(Printable, AControlCharacterIsFoundWhereverItIsAndTextIsNotOne) {
  EXPECT_FALSE(has_control_character("FTAB12CD \xc3\xa9\xe2\x82\xac"));
  EXPECT_TRUE(has_control_character(std::string("a\0", 2)));
  EXPECT_TRUE(has_control_character("tab\there"));
  EXPECT_TRUE(has_control_character("del\x7f"));
  EXPECT_TRUE(has_control_character("csi\xc2\x9b"));
  EXPECT_TRUE(has_control_character("nel\xc2\x85"));
  EXPECT_FALSE(has_control_character("nbsp\xc2\xa0")) << "U+00A0 is text";
  EXPECT_TRUE(has_control_character("ab\xe2\x80\xae" "c"));
  EXPECT_FALSE(has_control_character("em\xe2\x80\x94" "dash"));
}

}  // namespace
}  // namespace falconry
