// How a message names a limit that was reached (core/README.md "Limits"). Each limit has one
// neutral name, the same on the command line (`--NAME`) and in the IDE (Model > Limits...,
// where every field shows that name), so a CLI user and an IDE user both know what to change.
#pragma once

#include <string>
#include <string_view>

namespace acumen {

// "limit max-objects: --max-objects, or Model > Limits... in the IDE"
inline std::string limitSetting(std::string_view name) {
  std::string n(name);
  return "limit " + n + ": --" + n + ", or Model > Limits... in the IDE";
}

}  // namespace acumen
