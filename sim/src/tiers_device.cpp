#include "uwb/sim/tiers_device.hpp"

#include "uwb/sim/tiers_format.hpp"

namespace uwb::sim {

double TiersTiming::round_seconds(std::size_t anchors) const {
  const double pairs = static_cast<double>(anchors) * static_cast<double>(anchors > 0 ? anchors - 1 : 0);
  return pairs * (pair_timeout_s + measurements_per_pair * measurement_interval_s);
}

TiersDevice::TiersDevice(ByteSink& out, World& world, bool initiator, TiersTiming timing)
    : EmulatedDevice(out), world_(world), initiator_(initiator), timing_(timing) {}

void TiersDevice::boot(TimePoint) {
  pending_.clear();
  out_.write_record(kTiersBootLine, kTiersLineEnd);
  if (initiator_) out_.write_record(kTiersWaitingLine, kTiersLineEnd);
}

void TiersDevice::receive(std::string_view bytes, TimePoint now) {
  if (!initiator_ || round_in_progress()) return;  // the firmware is busy ranging
  if (bytes.find('S') == std::string_view::npos) return;
  ++rounds_;
  // Measured at the start; the output comes when the firmware would have finished.
  const RangingRound round = world_.anchor_round(timing_.measurements_per_pair);
  const std::size_t n = round.size();
  const double per_pair = timing_.pair_timeout_s +
                          timing_.measurements_per_pair * timing_.measurement_interval_s;
  // Each anchor in turn polls the N-1 others, then hands the initiator role on.
  for (std::size_t k = 0; k < n; ++k) {
    const TimePoint at = now + from_seconds(per_pair * static_cast<double>((k + 1) * (n - 1)));
    pending_.push_back({at, std::string(kTiersHandoverLine), std::string(kTiersLineEnd)});
  }
  const TimePoint done = now + from_seconds(timing_.round_seconds(n));
  for (std::string& row : format_tiers_rows(round)) {
    pending_.push_back({done, std::move(row), std::string(kTiersRowEnd)});
  }
  pending_.push_back({done, std::string(), std::string(kTiersRowEnd)});
  pending_.push_back({done, std::string(kTiersWaitingLine), std::string(kTiersLineEnd)});
}

void TiersDevice::tick(TimePoint now) {
  while (!pending_.empty() && pending_.front().at <= now) {
    out_.write_record(pending_.front().body, pending_.front().terminator);
    pending_.pop_front();
  }
}

std::optional<TimePoint> TiersDevice::next_deadline() const {
  if (pending_.empty()) return std::nullopt;
  return pending_.front().at;
}

}  // namespace uwb::sim
