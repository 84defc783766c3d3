#include "spatialpin/util/bounded_text.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "spatialpin/util/expect_error_test.h"

namespace spatialpin {
namespace {

using ::testing::HasSubstr;
using testing::ErrorOf;

TEST(BoundedText, NamesTheCapThatIsBroken) {
  EXPECT_FALSE(TextBoundsProblem("short\nlines\n", 100, 10));
  EXPECT_EQ(TextBoundsProblem(std::string(101, 'a'), 100, 1000), "is 101 bytes long (limit 100)");
  EXPECT_EQ(TextBoundsProblem("ok\n" + std::string(11, 'a') + "\nok", 100, 10), "line 2 is 11 bytes long (limit 10)");
  EXPECT_EQ(TextBoundsProblem(std::string(10, 'a'), 100, 10), std::nullopt);
}

TEST(BoundedText, ExcerptCutsAtACharacterBoundary) {
  EXPECT_EQ(Excerpt("abc", 10), "abc");
  EXPECT_EQ(Excerpt("abcdef", 3), "abc... (3 more bytes)");
  // "é" is two bytes; a cut after its first byte moves before it.
  EXPECT_EQ(Excerpt("ab\xC3\xA9z", 3), "ab... (3 more bytes)");
}

TEST(BoundedText, Utf8ProblemsNameTheByte) {
  EXPECT_FALSE(Utf8Problem("plain ascii"));
  EXPECT_FALSE(Utf8Problem("caf\xC3\xA9 \xE2\x88\x92 \xF0\x9F\x98\x80"));
  EXPECT_EQ(Utf8Problem("How far\xFF?"), "byte 8 (0xff) is not UTF-8");
  EXPECT_EQ(Utf8Problem("\xC3"), "byte 1 (0xc3) is not UTF-8");          // cut short
  EXPECT_EQ(Utf8Problem("a\xC0\xAF"), "byte 2 (0xc0) is not UTF-8");      // overlong '/'
  EXPECT_EQ(Utf8Problem("\xED\xA0\x80"), "byte 1 (0xed) is not UTF-8");  // a surrogate
}

TEST(BoundedText, NumbersOutOfRangeAreErrorsNamingTheField) {
  EXPECT_EQ(ToInt("42", "id"), 42);
  EXPECT_EQ(ToInt("-7", "id"), -7);
  EXPECT_DOUBLE_EQ(ToDouble("2.5", "angle"), 2.5);
  EXPECT_DOUBLE_EQ(ToDouble("1e-320", "angle"), 1e-320);  // underflow is harmless
  const std::string digits400(400, '9');
  EXPECT_THAT(ErrorOf([&] { ToInt(digits400, "object id"); }), HasSubstr("object id: '9999"));
  EXPECT_THAT(ErrorOf([&] { ToInt(digits400, "object id"); }), HasSubstr("is not a number in range"));
  EXPECT_LT(ErrorOf([&] { ToInt(digits400, "object id"); }).size(), 200u);
  EXPECT_THAT(ErrorOf([] { ToInt("99999999999999999999", "id"); }), HasSubstr("not a number in range"));
  EXPECT_THAT(ErrorOf([] { ToInt("4294967296", "id"); }), HasSubstr("not a number in range"));
  EXPECT_THAT(ErrorOf([&] { ToDouble(digits400, "angle"); }), HasSubstr("angle: "));
  EXPECT_THAT(ErrorOf([] { ToDouble("1e999", "angle"); }), HasSubstr("not a number in range"));
  EXPECT_THAT(ErrorOf([] { ToDouble("x", "angle"); }), HasSubstr("not a number in range"));
}

}  // namespace
}  // namespace spatialpin
