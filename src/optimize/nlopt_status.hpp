// NLopt's result code as the word that solver outcomes report (GlobalResult::status,
// FreeStart::status): NLopt's own names (nlopt_result_to_string, NLopt >= 2.7), so the global
// stage and the derivative-free local stage cannot spell them differently.
#pragma once

#include <nlopt.hpp>

namespace vacts::optimize {

/// "SUCCESS", "MAXEVAL_REACHED", "ROUNDOFF_LIMITED", ...; "UNKNOWN" for a code NLopt does not name.
inline const char* nlopt_status_text(nlopt::result r) {
  const char* s = nlopt_result_to_string(static_cast<nlopt_result>(r));
  return s != nullptr ? s : "UNKNOWN";
}

}  // namespace vacts::optimize
