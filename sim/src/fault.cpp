#include "uwb/sim/fault.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace uwb::sim {

const char* to_string(FaultKind kind) {
  switch (kind) {
    case FaultKind::Garbage: return "garbage";
    case FaultKind::Truncate: return "truncate";
    case FaultKind::Vanish: return "vanish";
    case FaultKind::StuckTlv: return "stuck_tlv";
    case FaultKind::Hang: return "hang";
  }
  return "?";
}

std::optional<FaultKind> fault_kind_from_string(std::string_view name) {
  for (FaultKind k : {FaultKind::Garbage, FaultKind::Truncate, FaultKind::Vanish,
                      FaultKind::StuckTlv, FaultKind::Hang}) {
    if (name == to_string(k)) return k;
  }
  return std::nullopt;
}

Fault make_fault(FaultKind kind, std::string port, std::optional<double> amount) {
  Fault f;
  f.kind = kind;
  f.port = std::move(port);
  switch (kind) {
    case FaultKind::Garbage:
    case FaultKind::Truncate: {
      const double v = amount.value_or(kind == FaultKind::Garbage ? 32.0 : 1.0);
      if (!(v >= 1.0 && v <= 100000.0) || std::floor(v) != v) {
        throw std::invalid_argument(std::string(to_string(kind)) + ": count must be a whole number 1..100000");
      }
      f.count = static_cast<int>(v);
      break;
    }
    case FaultKind::Vanish:
    case FaultKind::StuckTlv:
    case FaultKind::Hang: {
      const double v = amount.value_or(2.0);
      if (!(v >= 0.0) || !std::isfinite(v)) {
        throw std::invalid_argument(std::string(to_string(kind)) + ": duration must be >= 0 seconds");
      }
      if (v == 0.0 && kind != FaultKind::Vanish) {
        throw std::invalid_argument(std::string(to_string(kind)) + ": duration must be > 0 seconds");
      }
      f.duration_s = v;
      break;
    }
  }
  return f;
}

Fault parse_fault_command(std::string_view line) {
  std::istringstream in{std::string(line)};
  std::string kind, port, amount, extra;
  in >> kind >> port >> amount >> extra;
  if (kind.empty()) throw std::invalid_argument("empty command");
  const auto k = fault_kind_from_string(kind);
  if (!k) {
    throw std::invalid_argument("unknown fault '" + kind +
                                "' (expected garbage, truncate, vanish, stuck_tlv or hang)");
  }
  if (port.empty()) throw std::invalid_argument(kind + ": missing the device's port");
  if (!extra.empty()) throw std::invalid_argument(kind + ": too many arguments");
  std::optional<double> value;
  if (!amount.empty()) {
    std::size_t used = 0;
    try {
      value = std::stod(amount, &used);
    } catch (const std::logic_error&) {
      used = 0;
    }
    if (used != amount.size()) throw std::invalid_argument(kind + ": '" + amount + "' is not a number");
  }
  return make_fault(*k, port, value);
}

}  // namespace uwb::sim
