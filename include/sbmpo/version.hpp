#pragma once
//! @file version.hpp
//! The single place where the sbmpo version is set. CMake reads it from here.

#define SBMPO_VERSION_MAJOR 0
#define SBMPO_VERSION_MINOR 1
#define SBMPO_VERSION_PATCH 0

namespace sbmpo {
//! Version string, "MAJOR.MINOR.PATCH".
inline constexpr const char* version_string = "0.1.0";
}  // namespace sbmpo
