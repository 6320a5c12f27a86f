#include "core/base/enum_names.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace camloc {
namespace {

using ::testing::HasSubstr;

enum class Colour { kRed, kGreen, kBlue, kUnlisted };

constexpr EnumName<Colour> kColourNames[] = {
    {Colour::kRed, "red"}, {Colour::kGreen, "green"}, {Colour::kGreen, "vert"}, {Colour::kBlue, "blue"}};

TEST(EnumNames, NameOfGivesTheFirstEntryOfAValue) {
  EXPECT_STREQ(NameOf(kColourNames, Colour::kRed), "red");
  EXPECT_STREQ(NameOf(kColourNames, Colour::kGreen), "green");
  EXPECT_STREQ(NameOf(kColourNames, Colour::kBlue), "blue");
  EXPECT_STREQ(NameOf(kColourNames, Colour::kUnlisted), "unknown");
}

TEST(EnumNames, ParseAcceptsNamesAndAliases) {
  for (Colour c : {Colour::kRed, Colour::kGreen, Colour::kBlue}) {
    auto parsed = ParseName(kColourNames, NameOf(kColourNames, c), "colour");
    ASSERT_TRUE(parsed.ok()) << parsed.message();
    EXPECT_EQ(*parsed, c);
  }
  auto alias = ParseName(kColourNames, "vert", "colour");
  ASSERT_TRUE(alias.ok());
  EXPECT_EQ(*alias, Colour::kGreen);
}

TEST(EnumNames, CaseMattersUnlessAskedOtherwise) {
  EXPECT_FALSE(ParseName(kColourNames, "Red", "colour").ok());
  EXPECT_FALSE(ParseName(kColourNames, "re", "colour").ok());
  EXPECT_FALSE(ParseName(kColourNames, "redd", "colour").ok());
  auto any_case = ParseName(kColourNames, "BLUE", "colour", NameCase::kIgnore);
  ASSERT_TRUE(any_case.ok());
  EXPECT_EQ(*any_case, Colour::kBlue);
}

TEST(EnumNames, ErrorNamesWhatWasGivenAndListsTheNamesWithoutAliases) {
  auto bad = ParseName(kColourNames, "purple", "colour");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.message(), "unknown colour 'purple' (expected red, green or blue)");
  EXPECT_THAT(ParseName(kColourNames, "", "colour").message(), HasSubstr("unknown colour ''"));
}

TEST(EnumNames, ListNamesOfShortTables) {
  constexpr EnumName<Colour> one[] = {{Colour::kRed, "red"}};
  constexpr EnumName<Colour> two[] = {{Colour::kRed, "red"}, {Colour::kRed, "rouge"}, {Colour::kBlue, "blue"}};
  EXPECT_EQ(ListNames(one), "red");
  EXPECT_EQ(ListNames(two), "red or blue");
}

}  // namespace
}  // namespace camloc
