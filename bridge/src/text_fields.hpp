// Strict field parsers for the text protocols (internal). Each accepts exactly its format and
// nothing else (no locale, no exponent, no "inf"), so garbled input is recognised as such.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

namespace uwb::bridge::text {

// Strips ' ' and '\t' at both ends.
std::string_view trim(std::string_view s);

// Splits at every ','; "a,,b," gives {"a", "", "b", ""}. At most max_fields fields: returns
// nullopt when there are more.
std::optional<std::vector<std::string_view>> split_commas(std::string_view s, std::size_t max_fields);

// 1..digits decimal digits, no sign: value <= max.
std::optional<uint32_t> parse_unsigned(std::string_view s, uint32_t max, std::size_t max_digits);

// [-]digits[.digits], at most 12 characters: metres as PANS prints them ("7.94", "-1.97", "0").
std::optional<double> parse_decimal(std::string_view s);

// Exactly four hex digits (either case): a PANS 16-bit address ("022E").
std::optional<uint16_t> parse_hex4(std::string_view s);

// True when every byte is printable ASCII (0x20..0x7E) or a tab.
bool printable(std::string_view s);

}  // namespace uwb::bridge::text
