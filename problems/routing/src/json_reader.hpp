#pragma once
// The policy loader's JSON reader (issue 26: the on-board load within 5 ms). A strict
// recursive-descent reader of RFC 8259 JSON into the nlohmann::json DOM that nlohmann's own parser
// builds for the same text (numbers by std::from_chars: unsigned / signed integers and doubles as
// nlohmann types them; duplicate keys: the last wins). It accepts a subset on purpose: a string
// with an escape or a non-ASCII byte is handed to nlohmann token by token, and anything else it
// does not take (a number outside the double range, an integer past 64 bits, nesting deeper than
// 256, any syntax error) makes it return false, and the caller parses the whole text with
// nlohmann, whose verdict and messages stay the authority for every invalid file.
#include <nlohmann/json.hpp>
#include <string_view>

namespace areabench::routing::detail {

// true: `out` holds the document. false: not read (out unspecified); use nlohmann::json::parse.
bool fast_json_parse(std::string_view text, nlohmann::json& out);

}  // namespace areabench::routing::detail
