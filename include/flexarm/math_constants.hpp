#pragma once
/// @file π, spelled once (C++17 has no std::numbers).
namespace flexarm {

inline constexpr double pi = 3.14159265358979323846;

}  // namespace flexarm
