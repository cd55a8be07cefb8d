// Profiles: the shipped ones parse and say what they set; anything but one flat object of
// known keys and valid values is refused by name.
#include "shs/profile.h"

#include <gtest/gtest.h>

#include <string>

#include "shs/error.h"

namespace shs {
namespace {

TEST(Profile, ShippedProfilesParse) {
  const Profile fast = LoadProfile("fast", SHS_PROFILE_DIR);
  EXPECT_EQ(fast.candidates, uint64_t{1} << 16);
  EXPECT_EQ(fast.mode, SampleMode::kMixture);
  EXPECT_EQ(fast.prune, 0.03);
  const Profile balanced = LoadProfile("balanced", SHS_PROFILE_DIR);
  EXPECT_EQ(balanced.candidates, uint64_t{1} << 20);
  const Profile exact = LoadProfile(std::string(SHS_PROFILE_DIR) + "/exact.json", "unused");
  EXPECT_EQ(exact.mode, SampleMode::kExact);
  EXPECT_EQ(exact.exhaustion, Exhaustion::kExtend);
  EXPECT_EQ(exact.generator, GeneratorKind::kCounter);
  for (const Profile& p : {fast, balanced, exact}) EXPECT_FALSE(p.description.empty());
  EXPECT_THROW(LoadProfile("no-such-profile", SHS_PROFILE_DIR), Error);
}

TEST(Profile, OnlyOneFlatObjectOfKnownKeys) {
  const Profile empty = ParseProfile(" { } ", "p");
  EXPECT_FALSE(empty.mode.has_value());
  const auto message = [](const std::string& text) {
    try {
      ParseProfile(text, "p.json");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message(R"({"colour": "blue"})").find("p.json: unknown key \"colour\""),
            std::string::npos);
  EXPECT_NE(message(R"({"mode": "exact", "mode": "mixture"})").find("\"mode\" appears twice"),
            std::string::npos);
  EXPECT_NE(message(R"({"mode": "paper"})").find("\"mode\": unknown value \"paper\""),
            std::string::npos);
  EXPECT_NE(message(R"({"mode": 3})").find("\"mode\" takes a string"), std::string::npos);
  EXPECT_NE(message(R"({"candidates": 1.5})").find("is not an integer"), std::string::npos);
  EXPECT_NE(message(R"({"candidates": 0})").find("is not an integer"), std::string::npos);
  EXPECT_NE(message(R"({"prune": 1})").find("outside [0, 1)"), std::string::npos);
  EXPECT_NE(message(R"({"prune": "a"})").find("expected a finite number"), std::string::npos);
  EXPECT_NE(message(R"({"mode": {"x": 1}})").find("takes a string"), std::string::npos);
  EXPECT_NE(message(R"({} {})").find("text after the object"), std::string::npos);
  EXPECT_NE(message(R"({"mode": "exact")").find("expected '}'"), std::string::npos);
  EXPECT_NE(message("").find("expected '{'"), std::string::npos);
}

}  // namespace
}  // namespace shs
