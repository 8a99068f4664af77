#pragma once
// Catch2 matchers shared by the test suites.
#include <catch2/catch.hpp>

#include <exception>
#include <initializer_list>
#include <string>
#include <vector>

namespace inklearn::test {

/// Matches an exception whose message contains every one of `parts`.
class MessageHas : public Catch::MatcherBase<std::exception> {
 public:
  MessageHas(std::initializer_list<std::string> parts) : parts_(parts) {}
  bool match(const std::exception& e) const override {
    for (const auto& p : parts_)
      if (std::string(e.what()).find(p) == std::string::npos) return false;
    return true;
  }
  std::string describe() const override {
    std::string s = "has a message containing";
    for (const auto& p : parts_) s += " '" + p + "'";
    return s;
  }

 private:
  std::vector<std::string> parts_;
};

}  // namespace inklearn::test
