#pragma once
// ObservationRounds: the observations of several simulators (streams) waiting to be acted on,
// and which of them go together into the next round. In reproducible mode a round takes one
// observation of every present stream, so that the order of replay additions and updates is
// fixed by the streams' seqs and not by arrival; a stream silent for `stream_timeout` seconds
// while another waits leaves the rounds (its simulator died or hangs) and rejoins with its next
// observation. In async mode (or with one stream) whatever waits is acted on at once.
//
// ROS-free and header-only (a template over the node's message pointer type): the node offers
// what its callbacks receive and acts on what next_round() and take() give it; the tests drive
// it with plain values and a fake clock (seconds of any monotonic clock).

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace prospec::agent {

template <typename Message>
class ObservationRounds {
 public:
  // What offer() did, for the node's log lines.
  struct Offered {
    bool rejoined = false;    // the stream had left the rounds and is back
    bool replaced = false;    // a re-send of the newest waiting one: it took its place
    std::size_t dropped = 0;  // 0, or the queue length when the oldest was dropped
  };
  struct Round {
    std::vector<int> streams;  // each has an observation waiting: take() one of each, in order
    std::vector<int> left;     // streams that left the rounds now (silent past the timeout)
  };

  // streams >= 1; max_pending >= 1 (per stream: a lock-step simulator has one or two waiting);
  // stream_timeout > 0 s. Throws std::invalid_argument otherwise.
  ObservationRounds(int streams, bool complete_rounds, double stream_timeout,
                    std::size_t max_pending)
      : complete_rounds_(complete_rounds && streams > 1),
        stream_timeout_(stream_timeout),
        max_pending_(max_pending),
        streams_(streams > 0 ? static_cast<std::size_t>(streams) : 0) {
    if (streams < 1) throw std::invalid_argument("ObservationRounds: needs at least one stream");
    if (max_pending < 1) throw std::invalid_argument("ObservationRounds: max_pending must be >= 1");
    if (!(stream_timeout > 0)) {
      throw std::invalid_argument("ObservationRounds: stream_timeout must be > 0");
    }
  }

  // An observation of `stream` with `seq`, arrived at `now`. The same seq as the newest one
  // waiting replaces it (the simulator published it again); a full queue drops its oldest.
  Offered offer(int stream, uint64_t seq, Message message, double now) {
    auto& s = at(stream);
    Offered offered;
    if (!s.present) {
      s.present = true;
      offered.rejoined = true;
    }
    if (!s.pending.empty() && s.pending.back().seq == seq) {
      s.pending.back().message = std::move(message);
      offered.replaced = true;
      return offered;
    }
    if (s.pending.empty()) s.waiting_since = now;
    if (s.pending.size() >= max_pending_) {
      offered.dropped = s.pending.size();
      s.pending.pop_front();
    }
    s.pending.push_back({seq, std::move(message)});
    return offered;
  }

  // The next round at `now`, or nullopt: nothing waits, or (complete rounds) a present stream
  // has nothing yet and the oldest waiting observation has waited less than stream_timeout.
  // When the timeout has passed, the silent streams leave the rounds (Round::left).
  std::optional<Round> next_round(double now) {
    Round round;
    bool complete = true;
    double oldest = now;
    for (std::size_t i = 0; i < streams_.size(); ++i) {
      const auto& s = streams_[i];
      if (!s.pending.empty()) {
        round.streams.push_back(static_cast<int>(i));
        if (s.waiting_since < oldest) oldest = s.waiting_since;
      } else if (s.present) {
        complete = false;
      }
    }
    if (round.streams.empty()) return std::nullopt;
    if (complete_rounds_ && !complete) {
      if (now - oldest < stream_timeout_) return std::nullopt;
      for (std::size_t i = 0; i < streams_.size(); ++i) {
        auto& s = streams_[i];
        if (!s.pending.empty() || !s.present) continue;
        s.present = false;
        round.left.push_back(static_cast<int>(i));
      }
    }
    return round;
  }

  // The oldest observation waiting on `stream` (which must have one: next_round named it);
  // the next one, if any, waits from `now`.
  Message take(int stream, double now) {
    auto& s = at(stream);
    if (s.pending.empty()) {
      throw std::logic_error("ObservationRounds::take: stream " + std::to_string(stream) +
                             " has nothing waiting");
    }
    Message message = std::move(s.pending.front().message);
    s.pending.pop_front();
    s.waiting_since = now;
    return message;
  }

  std::size_t waiting(int stream) const { return at(stream).pending.size(); }
  bool present(int stream) const { return at(stream).present; }

 private:
  struct Pending {
    uint64_t seq;
    Message message;
  };
  struct Stream {
    std::deque<Pending> pending;  // in arrival order
    double waiting_since = 0;     // when the front began to wait
    bool present = true;          // in the rounds
  };

  Stream& at(int stream) {
    check(stream);
    return streams_[static_cast<std::size_t>(stream)];
  }
  const Stream& at(int stream) const {
    check(stream);
    return streams_[static_cast<std::size_t>(stream)];
  }
  void check(int stream) const {
    if (stream < 0 || static_cast<std::size_t>(stream) >= streams_.size()) {
      throw std::out_of_range("ObservationRounds: no stream " + std::to_string(stream));
    }
  }

  bool complete_rounds_;
  double stream_timeout_;
  std::size_t max_pending_;
  std::vector<Stream> streams_;
};

}  // namespace prospec::agent
