// The error convention (star/Status.hpp) as a caller meets it: a failure always has a message,
// reading a value that is not there is caught, and a named result turns into a Status.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "star/Property.hpp"
#include "star/Status.hpp"

namespace {

using star::Expected;
using star::Status;
using ::testing::HasSubstr;

Expected<int> parsePositive(const std::string& text) {
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos)
    return Status::Failure("'" + text + "' is not a positive whole number");
  return std::stoi(text);
}

TEST(Status, OkHasNoMessageAndAFailureKeepsItsContext) {
  EXPECT_TRUE(Status::Ok().ok());
  EXPECT_EQ(Status::Ok().message(), "");
  const Status s = Status::Failure("no such file").prefixed("property Urdf");
  EXPECT_FALSE(s);
  EXPECT_EQ(s.message(), "property Urdf: no such file");
  EXPECT_TRUE(Status::Ok().prefixed("ignored").ok());
}

TEST(Expected, AValueOrTheStatusWhyNot) {
  const Expected<int> good = parsePositive("42");
  ASSERT_TRUE(good.ok());
  EXPECT_EQ(good.value(), 42);
  EXPECT_TRUE(good.status().ok());
  EXPECT_EQ(good.message(), "");

  const Expected<int> bad = parsePositive("4x2");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.message(), "'4x2' is not a positive whole number");
  EXPECT_EQ(bad.status().message(), bad.error().message());
}

TEST(Expected, ReadingAValueThatIsNotThereThrowsInsteadOfReadingGarbage) {
  const Expected<std::string> bad = Status::Failure("nothing here");
  EXPECT_THROW((void)bad.value(), tl::bad_expected_access<Status>);
}

TEST(Expected, AnOkStatusGivenAsAFailureStillSaysSomething) {
  // A caller that returns Status::Ok() where a value was due gets a failure, not a silent empty
  // value.
  const Expected<int> e = Status::Ok();
  ASSERT_FALSE(e.ok());
  EXPECT_THAT(e.message(), HasSubstr("without a message"));
}

enum class Door { Open, Locked, Jammed };

TEST(Result, TheFirstCodeIsSuccessAndAFailureBecomesAStatus) {
  using DoorResult = star::Result<Door>;
  EXPECT_TRUE(DoorResult::success().ok());
  EXPECT_TRUE(DoorResult::success().status().ok());
  const DoorResult r = DoorResult::failure(Door::Jammed, "door 3 is jammed");
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.code, Door::Jammed);
  EXPECT_EQ(r.status().message(), "door 3 is jammed");
}

TEST(Validator, AValidatorAnswersWithAStatus) {
  star::VProperty<double> p{"Gain", 1.0, "", "a gain", star::valid::inRange(0.0, 2.0)};
  EXPECT_TRUE(p.set(1.5).ok());
  const Status s = p.set(3.0);
  EXPECT_FALSE(s);
  EXPECT_THAT(s.message(), HasSubstr("out of range [0, 2]"));
  EXPECT_DOUBLE_EQ(p.get(), 1.5);  // a refused value changes nothing

  star::VProperty<std::string> name{"Name", "arm", "", "a name",
                                    [](const std::string& v) -> Status {
                                      if (v.find(' ') != std::string::npos)
                                        return Status::Failure("no spaces in a name");
                                      return Status::Ok();
                                    }};
  EXPECT_EQ(name.set("my arm").message(), "no spaces in a name");
  EXPECT_TRUE(name.set("my_arm").ok());
}

}  // namespace
