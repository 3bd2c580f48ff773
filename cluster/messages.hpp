#pragma once
//! The messages between the ranks of an MPI campaign, layout version kMessageLayout
//! (docs/cluster.md, "Message layout"): a 16-byte header (magic "GCTM", the layout version, the
//! kind, a sequence number) and a body of the kind's fields in a fixed order (cluster/wire.hpp).
//! Rank 0 sends trials and control messages; the other ranks send their hello, results and
//! errors. A message that does not decode is refused with MessageError, never half read.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "cluster/wire.hpp"
#include "sim/trial.hpp"

namespace graspctl::cluster {

//! The layout version every message carries; a rank of another layout is refused.
inline constexpr std::uint16_t kMessageLayout = 3;
//! Size of the header in front of every body [bytes].
inline constexpr std::size_t kHeaderBytes = 16;
//! Most parameters one trial may carry (far more than graspctl has).
inline constexpr std::uint32_t kMaxTrialParams = 10000;

enum class MessageKind : std::uint8_t {
  kHello = 1,       //!< worker to rank 0, first: how many trials it runs at a time, where
  kStart = 2,       //!< rank 0 to worker: the campaign is ready, trials follow
  kTrial = 3,       //!< rank 0 to worker: run this trial
  kResult = 4,      //!< worker to rank 0: the result of the trial with the same sequence number
  kTrialError = 5,  //!< worker to rank 0: the trial with that sequence number threw
  kAbort = 6,       //!< rank 0 to worker: end the trials in progress now (unstored)
  kStop = 7,        //!< rank 0 to worker: no more trials; end and say bye
  kBye = 8,         //!< worker to rank 0, last: nothing more comes from it
};

//! "hello", "start", "trial", ...
const char* to_string(MessageKind kind) noexcept;

//! What a worker rank tells rank 0 when it starts.
struct Hello {
  int jobs = 1;  //!< trials it runs at a time (its threads)
  std::int64_t pid = 0;
  std::uint64_t data = 0;  //!< its data files' fingerprint (cluster/data_fingerprint.hpp)
  int cores = 0;           //!< the cores it may run on
  std::string host;
  friend bool operator==(const Hello&, const Hello&) = default;
};

//! A trial function's exception, carried back to rank 0 to be thrown there.
struct TrialError {
  bool config = false;  //!< a graspctl::ConfigError (bad input): rank 0 throws ConfigError
  std::string what;
  friend bool operator==(const TrialError&, const TrialError&) = default;
};

//! One decoded message. body holds the kind's fields: Hello, TrialSpec, TrialResult (without its
//! spec, which rank 0 keeps), TrialError, or nothing for the control messages.
struct Message {
  MessageKind kind = MessageKind::kStop;
  std::uint64_t sequence = 0;  //!< the trial's hand-off number; 0 for control messages
  std::variant<std::monostate, Hello, TrialSpec, TrialResult, TrialError> body;
};

std::vector<std::byte> encode_hello(const Hello& hello);
std::vector<std::byte> encode_trial(std::uint64_t sequence, const TrialSpec& spec);
//! Every field of the result but its spec (outcome, reason, metrics, timing, verdict).
std::vector<std::byte> encode_result(std::uint64_t sequence, const TrialResult& result);
std::vector<std::byte> encode_trial_error(std::uint64_t sequence, const TrialError& error);
//! kStart, kAbort, kStop or kBye: a header alone.
std::vector<std::byte> encode_control(MessageKind kind);

//! Decodes one whole message; throws MessageError naming the field for a message that is short,
//! of another magic or layout, of an unknown kind, with a value out of range or with bytes left
//! over.
Message decode(std::span<const std::byte> bytes);

}  // namespace graspctl::cluster
