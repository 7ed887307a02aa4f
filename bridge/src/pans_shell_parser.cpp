#include "uwb/bridge/pans_shell_parser.hpp"

#include <string_view>

#include "text_fields.hpp"

namespace uwb::bridge {

namespace {

constexpr std::string_view kPrompt = "dwm> ";
constexpr std::string_view kTlvReply = "\x40\x01\x01";
// A DIST line for n anchors has 2 + 6n fields, plus 5 for POS; 1 KiB cannot hold more than ~200.
constexpr std::size_t kMaxFields = 2 + 6 * 255 + 5;

bool is_info_line(std::string_view line) {
  // "[000044.950 INF] ..." : '[', digits and '.', ' ', a level, ']'.
  if (line.size() < 4 || line.front() != '[') return false;
  const std::size_t close = line.find(']');
  if (close == std::string_view::npos) return false;
  const std::string_view inside = line.substr(1, close - 1);
  const std::size_t space = inside.find(' ');
  if (space == 0 || space == std::string_view::npos || space + 1 == inside.size()) return false;
  for (std::size_t i = 0; i < space; ++i) {
    const char c = inside[i];
    if (!((c >= '0' && c <= '9') || c == '.')) return false;
  }
  return true;
}

}  // namespace

PansShellParser::PansShellParser() : lines_(kMaxLine) {}

std::vector<ShellEvent> PansShellParser::feed(const uint8_t* data, std::size_t size) {
  std::vector<ShellEvent> out;
  stats_.bytes += size;
  for (std::size_t k = 0; k < size; ++k) on_byte(static_cast<char>(data[k]), out);
  return out;
}

void PansShellParser::reset() {
  stats_.bytes_dropped += lines_.clear();
  after_prompt_ = false;
}

void PansShellParser::on_byte(char c, std::vector<ShellEvent>& out) {
  switch (lines_.push(c)) {
    case LineBuffer::Result::Line:
      ++stats_.lines;
      on_line(lines_.line(), out);
      after_prompt_ = false;
      return;
    case LineBuffer::Result::DroppedLine:
      ++stats_.lines;
      ++stats_.lines_dropped;
      stats_.bytes_dropped += lines_.dropped_bytes();
      after_prompt_ = false;
      return;
    case LineBuffer::Result::Pending:
      break;
  }
  const std::string_view pending = lines_.pending();
  if (pending.size() >= kTlvReply.size() &&
      pending.substr(pending.size() - kTlvReply.size()) == kTlvReply) {
    lines_.erase_pending_suffix(kTlvReply.size());
    out.push_back(ShellEvent{ShellEvent::Kind::TlvModeReply, {}, {}});
    return;
  }
  // The prompt starts a line; a bare '\r' before it (no '\n') still counts as a line start.
  if (pending.size() >= kPrompt.size() && pending.substr(pending.size() - kPrompt.size()) == kPrompt &&
      pending.find_first_not_of('\r') == pending.size() - kPrompt.size()) {
    lines_.clear();
    after_prompt_ = true;
    out.push_back(ShellEvent{ShellEvent::Kind::Prompt, {}, {}});
  }
}

void PansShellParser::on_line(std::string_view line, std::vector<ShellEvent>& out) {
  if (!text::printable(line)) {
    ++stats_.lines_dropped;
    stats_.bytes_dropped += line.size();
    return;
  }
  if (line.substr(0, 5) == "DIST,") {
    if (auto update = parse_dist(line)) {
      ++stats_.frames_ok;
      out.push_back(ShellEvent{ShellEvent::Kind::TagUpdate, {}, std::move(*update)});
    } else {
      ++stats_.lines_dropped;
      ++stats_.frames_dropped;
      stats_.bytes_dropped += line.size();
    }
    return;
  }
  const std::string_view trimmed = text::trim(line);
  if (trimmed.empty()) return;
  ShellEvent::Kind kind = ShellEvent::Kind::TextLine;
  if (is_info_line(trimmed)) kind = ShellEvent::Kind::InfoLine;
  else if (after_prompt_) kind = ShellEvent::Kind::EchoLine;
  ++stats_.lines_ignored;
  out.push_back(ShellEvent{kind, std::string(trimmed), {}});
}

std::optional<ShellTagUpdate> PansShellParser::parse_dist(std::string_view line) {
  const auto fields = text::split_commas(line, kMaxFields);
  if (!fields || fields->size() < 2 || (*fields)[0] != "DIST") return std::nullopt;
  const auto& f = *fields;
  const auto n = text::parse_unsigned(f[1], 255, 3);
  if (!n) return std::nullopt;
  const std::size_t anchors_end = 2 + 6 * static_cast<std::size_t>(*n);
  if (f.size() != anchors_end && f.size() != anchors_end + 5) return std::nullopt;

  ShellTagUpdate update;
  update.anchors.reserve(*n);
  for (std::size_t i = 0; i < *n; ++i) {
    const std::size_t b = 2 + 6 * i;
    if (f[b] != "AN" + std::to_string(i)) return std::nullopt;
    const auto id = text::parse_hex4(f[b + 1]);
    const auto x = text::parse_decimal(f[b + 2]);
    const auto y = text::parse_decimal(f[b + 3]);
    const auto z = text::parse_decimal(f[b + 4]);
    const auto d = text::parse_decimal(f[b + 5]);
    if (!id || !x || !y || !z || !d) return std::nullopt;
    update.anchors.push_back(ShellAnchorRange{*id, *x, *y, *z, *d});
  }
  if (f.size() == anchors_end + 5) {
    if (f[anchors_end] != "POS") return std::nullopt;
    const auto x = text::parse_decimal(f[anchors_end + 1]);
    const auto y = text::parse_decimal(f[anchors_end + 2]);
    const auto z = text::parse_decimal(f[anchors_end + 3]);
    const auto qf = text::parse_unsigned(f[anchors_end + 4], 100, 3);
    if (!x || !y || !z || !qf) return std::nullopt;
    update.position = ReportedPosition{*x, *y, *z, static_cast<uint8_t>(*qf)};
  }
  return update;
}

}  // namespace uwb::bridge
