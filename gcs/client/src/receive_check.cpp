#include "skytrack/gcs/client/receive_check.hpp"

namespace skytrack::gcs {

ReceiveCheck::ReceiveCheck(std::optional<protocol::SigningKey> key, bool require_signed, const Clock& clock,
                           protocol::Signer* adopt)
    : require_signed_{require_signed} {
  if (!key) return;
  const auto policy = require_signed ? protocol::SigningPolicy::require_signed : protocol::SigningPolicy::accept_unsigned;
  down_.emplace(*key, policy, clock);
  up_.emplace(*key, policy, clock);
  down_->adopt_into(adopt);
  up_->adopt_into(adopt);
}

expected<void, protocol::Rejection> ReceiveCheck::check(ReceivePath path, const protocol::Frame& frame) {
  if (!verifying()) return {};
  return (path == ReceivePath::downlink ? *down_ : *up_).check(frame);
}

const protocol::VerifierStats* ReceiveCheck::stats(ReceivePath path) const {
  if (!verifying()) return nullptr;
  return &(path == ReceivePath::downlink ? *down_ : *up_).stats();
}

protocol::Verifier* ReceiveCheck::verifier(ReceivePath path) {
  if (!verifying()) return nullptr;
  return &(path == ReceivePath::downlink ? *down_ : *up_);
}

protocol::VerifierStats ReceiveCheck::stats() const {
  protocol::VerifierStats sum;
  if (!verifying()) return sum;
  for (const auto* v : {&*down_, &*up_}) {
    const auto& s = v->stats();
    sum.accepted_signed += s.accepted_signed;
    sum.accepted_unsigned += s.accepted_unsigned;
    sum.unsigned_frame += s.unsigned_frame;
    sum.bad_signature += s.bad_signature;
    sum.replay += s.replay;
    sum.too_old += s.too_old;
    sum.too_many_streams += s.too_many_streams;
  }
  return sum;
}

}  // namespace skytrack::gcs
