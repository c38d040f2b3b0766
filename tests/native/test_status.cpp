// The error style of every public header (rotkit/status.hpp).
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <utility>

#include "rotkit/status.hpp"

namespace rotkit {
namespace {

TEST(Status, DefaultIsOkAndACodeCarriesItsMessage) {
  const Status ok;
  EXPECT_TRUE(ok.ok());
  EXPECT_EQ(ok.code(), Code::ok);
  EXPECT_EQ(ok.message(), "");
  const Status bad(Code::out_of_range, "face 7 is out of range for 6 faces");
  EXPECT_FALSE(bad.ok());
  EXPECT_EQ(bad.code(), Code::out_of_range);
  EXPECT_EQ(bad.message(), "face 7 is out of range for 6 faces");
  // Without a message, the code's name.
  EXPECT_EQ(Status(Code::singular).message(), "singular");
}

TEST(Status, EveryCodeHasItsOwnName) {
  const Code codes[] = {Code::ok,         Code::invalid_argument, Code::out_of_range,   Code::non_finite,
                        Code::overflow,   Code::singular,         Code::reflection,     Code::not_affine,
                        Code::degenerate, Code::bad_topology,     Code::unsuitable_mesh};
  for (Code a : codes)
    for (Code b : codes)
      if (a != b) EXPECT_STRNE(code_name(a), code_name(b));
  EXPECT_STREQ(code_name(Code::unsuitable_mesh), "unsuitable_mesh");
}

TEST(Result, HoldsAValueOrTheStatusOfItsAbsence) {
  const Result<double> three = 3.0;
  ASSERT_TRUE(three.ok());
  EXPECT_EQ(*three, 3.0);
  EXPECT_EQ(three.code(), Code::ok);
  const Result<double> none = Status(Code::degenerate, "weights cancel");
  EXPECT_FALSE(none.ok());
  EXPECT_EQ(none.code(), Code::degenerate);
  EXPECT_EQ(none.message(), "weights cancel");
  EXPECT_THROW(none.value(), std::bad_optional_access);  // reading it is a bug, not a silent zero
}

TEST(Result, MoveOnlyValuesAndAnOkStatusWithoutValueIsAnError) {
  Result<std::unique_ptr<int>> p = std::make_unique<int>(5);
  ASSERT_TRUE(p.ok());
  const std::unique_ptr<int> taken = std::move(p).value();
  EXPECT_EQ(*taken, 5);
  // A Result must hold a value when ok: made from an ok Status it is an error instead.
  const Result<int> empty = Status();
  EXPECT_FALSE(empty.ok());
}

}  // namespace
}  // namespace rotkit
