#pragma once
// The secret that Plan, Execute and Recover need (Stop never does): random for each run unless
// the Token property fixes it or TokenFile names a file that holds it (written, readable by its
// owner only, when it does not exist yet), so that a page reconnects to a restarted deployment.
#include <string>

#include "star/Status.hpp"

namespace star::web_view {

// At least 16 characters of [A-Za-z0-9_-]: a URL carries it unescaped.
Status checkToken(const std::string& token);
// 32 hex digits from the system's random device.
std::string randomToken();
// `fixed` non-empty: that; else `file` non-empty: read it, or create it with a random token;
// else a random token. The failure says which property and what is wrong.
Expected<std::string> resolveToken(const std::string& fixed, const std::string& file);
// Compares in time independent of where they differ.
bool tokenMatches(const std::string& expected, const std::string& given);

}  // namespace star::web_view
