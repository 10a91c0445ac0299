#pragma once
// The staged real-time frame pipeline:
//
//   submit() -> [bounded lock-free input queue] -> decode (parallel) -> order restored ->
//   flare (serial, in order) -> { detect_morph || detect_diff } (concurrent, same frame) ->
//   join by frame -> fusion (parallel) -> order restored -> track (serial, in order) -> sink
//
// It knows nothing of the algorithms: the stages are callables over a Payload the caller
// defines. Threads come from a TBB task_arena of PipelineConfig::threads slots, none reserved
// for the submitting thread, so an external capture thread does not leave a worker idle. The
// number of frames inside the stages is bounded by max_in_flight; the input queue by
// input_queue_capacity, with a drop policy when it is full.
//
// Deadlines: every stage checks the frame's deadline (capture time + deadline_ns) on the
// injected core::Clock before it runs. A late frame is marked at that stage, no later stage runs on
// it, and it is dropped at one point, the sink, where it is counted (dropped_late) and handed to
// the sink callback with fate kLate. Before dropping, the runtime degrades: with less than
// degrade_slack_ns left when a frame reaches the detectors, differencing is skipped. A frame
// that leaves the input queue with less time left than completed frames recently needed from
// there to the sink is refused at admission (late at decode, no work done; see admit()).
// The sink sees every accepted frame exactly once, in order, whatever its fate.
//
// Sequential mode runs every stage inside submit() on the calling thread: deterministic.
// Thread-safety: submit() from one producer thread at a time; report() from any thread.

#include <oneapi/tbb/flow_graph.h>
#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/task_arena.h>

#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>

#include "core/clock.h"
#include "runtime/bounded_queue.h"
#include "runtime/pipeline_config.h"

namespace aotrack::runtime {

template <class Payload>
struct PipelineFrame {
  FrameTicket ticket;
  Payload data;
  // Set by the detector branches, which run concurrently; merged before fusion.
  bool morph_late = false;
  bool diff_late = false;
  std::string morph_failure, diff_failure;
};

template <class Payload>
struct PipelineStages {
  using Frame = PipelineFrame<Payload>;
  // Returns false with an error message when the frame cannot be decoded. Runs concurrently on
  // different frames.
  std::function<bool(Frame&, std::string& error)> decode;
  // In frame order, one frame at a time (stateful: temporal verification, previous frame).
  std::function<void(Frame&)> flare;
  // Concurrently with each other on the same frame: must write disjoint parts of the payload.
  // Each is called in frame order, one frame at a time.
  std::function<void(Frame&)> detect_morph;
  std::function<void(Frame&)> detect_diff;  // skipped when the frame is degraded
  std::function<void(Frame&)> fuse;         // concurrently on different frames
  std::function<void(Frame&)> track;        // in frame order, one frame at a time
  // In frame order, once per accepted frame, whatever its fate.
  std::function<void(const Frame&)> sink;
  // Optional: a frame that never entered the stages (input queue policy).
  std::function<void(const FrameTicket&)> dropped_at_input;
};

template <class Payload>
class FramePipeline {
 public:
  using Frame = PipelineFrame<Payload>;
  using Ptr = std::shared_ptr<Frame>;

  // Precondition: config.validate() is empty and every stage callable is set (programmer
  // errors: they throw std::invalid_argument).
  FramePipeline(const PipelineConfig& config, PipelineStages<Payload> stages,
                const core::Clock& clock)
      : cfg_(config),
        stages_(std::move(stages)),
        clock_(clock),
        input_(static_cast<unsigned>(config.input_queue_capacity)) {
    if (const std::string e = cfg_.validate(); !e.empty()) throw std::invalid_argument(e);
    if (!stages_.decode || !stages_.flare || !stages_.detect_morph || !stages_.detect_diff ||
        !stages_.fuse || !stages_.track || !stages_.sink) {
      throw std::invalid_argument("FramePipeline: every stage callable must be set");
    }
    if (!cfg_.sequential) build_graph();
  }

  ~FramePipeline() { drain(); }
  FramePipeline(const FramePipeline&) = delete;
  FramePipeline& operator=(const FramePipeline&) = delete;

  // Offers a frame. Returns false when the frame itself was dropped at the input (policy
  // kDropNewest with a full queue). With kDropOldest the oldest waiting frame is dropped instead
  // and this returns true.
  bool submit(Payload data, core::UtcNs capture_utc, std::uint64_t source_index) {
    counters_.submitted.fetch_add(1, std::memory_order_relaxed);
    auto f = std::make_shared<Frame>();
    f->ticket.source_index = source_index;
    f->ticket.capture_utc = capture_utc;
    f->ticket.deadline_utc = capture_utc + cfg_.deadline_ns;
    f->data = std::move(data);
    if (cfg_.sequential) {
      counters_.accepted.fetch_add(1, std::memory_order_relaxed);
      f->ticket.seq = next_seq_++;
      run_all_inline(*f);
      return true;
    }
    bool accepted_new = true;
    Ptr item = f;
    while (!input_.try_push(item)) {
      if (cfg_.drop_policy == DropPolicy::kDropNewest) {
        drop_input(f->ticket);
        accepted_new = false;
        break;
      }
      Ptr oldest;
      if (input_.try_pop(oldest)) drop_input(oldest->ticket);
    }
    if (accepted_new) counters_.accepted.fetch_add(1, std::memory_order_relaxed);
    update_max(counters_.input_depth_max, input_.size());
    pump();
    return accepted_new;
  }

  // Blocks until every accepted frame has reached the sink.
  void drain() {
    if (cfg_.sequential || !graph_) return;
    for (;;) {
      pump();
      arena_->execute([&] { graph_->wait_for_all(); });
      if (input_.empty() && in_flight_.load() == 0) break;
    }
  }

  PipelineReport report() const {
    return make_report(counters_, input_.size(), in_flight_.load(std::memory_order_relaxed));
  }
  const PipelineConfig& config() const { return cfg_; }

 private:
  using Join = tbb::flow::join_node<std::tuple<Ptr, Ptr>, tbb::flow::key_matching<std::uint64_t>>;

  void drop_input(const FrameTicket& t) {
    counters_.dropped_input.fetch_add(1, std::memory_order_relaxed);
    if (stages_.dropped_at_input) stages_.dropped_at_input(t);
  }

  StageCounters& sc(Stage s) { return counters_.stages[static_cast<std::size_t>(s)]; }

  void enqueue_for(Stage s) {
    const std::int64_t w = sc(s).waiting.fetch_add(1, std::memory_order_relaxed) + 1;
    update_max(sc(s).waiting_max, w);
  }

  // Runs one stage with the deadline check; returns false when the frame is late (and does not
  // run it). `late_flag` receives the lateness (the ticket for serial stages, a per-branch flag
  // for the concurrent detectors). An exception out of the stage is the frame's failure, never
  // the process's: it is counted (errors) and its message goes to `failure` ("<stage>: what").
  template <class Fn>
  bool run_stage(Stage s, Frame& f, bool& late_flag, std::string& failure, Fn&& fn) {
    const core::UtcNs t0 = clock_.now();
    if (t0 > f.ticket.deadline_utc) {
      late_flag = true;
      sc(s).late.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    // Isolated: a stage waiting inside its own parallel loops (OpenCV's and the detectors' run on
    // TBB) takes only its own tasks, never a concurrent stage's, which would hold this frame up
    // by however long the other stage's task runs.
    try {
      oneapi::tbb::this_task_arena::isolate([&] { fn(); });
    } catch (const std::exception& e) {
      failure = std::string(stage_name(s)) + ": " + e.what();
    } catch (...) {
      failure = std::string(stage_name(s)) + ": unknown exception";
    }
    if (!failure.empty()) sc(s).errors.fetch_add(1, std::memory_order_relaxed);
    sc(s).latency.record(clock_.now() - t0);
    sc(s).ran.fetch_add(1, std::memory_order_relaxed);
    return true;
  }
  // A stage that has the frame to itself: its exception fails the frame at once.
  template <class Fn>
  bool run_stage_or_fail(Stage s, Frame& f, bool& late_flag, Fn&& fn) {
    std::string failure;
    const bool ran = run_stage(s, f, late_flag, failure, std::forward<Fn>(fn));
    if (!failure.empty()) fail(f, std::move(failure));
    return ran;
  }
  void fail(Frame& f, std::string why) {
    f.ticket.fate = FrameFate::kFailed;
    f.ticket.failure = std::move(why);
  }

  // Admission control: a frame with less time left than completed frames have recently needed
  // from here to the sink would only be dropped part-way, having taken CPU from the frames
  // behind it: it is marked late at decode and passes through without work. Under sustained
  // overload the pipeline then completes some frames rather than none. Not applied while the
  // service time itself exceeds the deadline (nothing could be admitted, and the estimate would
  // never recover).
  void admit(Frame& f) {
    const core::UtcNs now = clock_.now();
    f.ticket.admitted_utc = now;
    const std::int64_t service = counters_.service_ema_ns.load(std::memory_order_relaxed);
    if (service > 0 && service < cfg_.deadline_ns && f.ticket.deadline_utc - now < service) {
      mark_late(f, Stage::kDecode);
      sc(Stage::kDecode).late.fetch_add(1, std::memory_order_relaxed);
      counters_.refused_admission.fetch_add(1, std::memory_order_relaxed);
    }
  }
  // One completed frame's time from admission to the sink, into the moving average.
  void record_service(std::int64_t s) {
    std::int64_t prev = counters_.service_ema_ns.load(std::memory_order_relaxed);
    std::int64_t next = 0;
    do {
      next = prev == 0 ? s : prev + (s - prev) / 8;
    } while (
        !counters_.service_ema_ns.compare_exchange_weak(prev, next, std::memory_order_relaxed));
  }

  void mark_late(Frame& f, Stage s) {
    f.ticket.fate = FrameFate::kLate;
    f.ticket.late_at = s;
  }

  // --- the stage bodies, shared by the graph and the sequential mode ---
  void do_decode(Frame& f) {
    if (f.ticket.fate != FrameFate::kCompleted) return;  // refused at admission
    bool late = false;
    std::string err;
    bool ok = true;
    if (!run_stage_or_fail(Stage::kDecode, f, late, [&] { ok = stages_.decode(f, err); })) {
      mark_late(f, Stage::kDecode);
    } else if (!ok && f.ticket.fate == FrameFate::kCompleted) {
      fail(f, err);
    }
  }
  void do_flare(Frame& f) {
    if (f.ticket.fate != FrameFate::kCompleted) return;
    bool late = false;
    if (!run_stage_or_fail(Stage::kFlare, f, late, [&] { stages_.flare(f); })) {
      mark_late(f, Stage::kFlare);
      return;
    }
    if (f.ticket.fate != FrameFate::kCompleted) return;
    if (cfg_.degrade_slack_ns > 0 && f.ticket.deadline_utc - clock_.now() < cfg_.degrade_slack_ns) {
      f.ticket.degraded = true;
      counters_.degraded.fetch_add(1, std::memory_order_relaxed);
    }
  }
  void do_morph(Frame& f) {
    if (f.ticket.fate != FrameFate::kCompleted) return;
    run_stage(Stage::kMorph, f, f.morph_late, f.morph_failure, [&] { stages_.detect_morph(f); });
  }
  void do_diff(Frame& f) {
    if (f.ticket.fate != FrameFate::kCompleted || f.ticket.degraded) return;
    run_stage(Stage::kDiff, f, f.diff_late, f.diff_failure, [&] { stages_.detect_diff(f); });
  }
  void do_fuse(Frame& f) {
    if (f.ticket.fate != FrameFate::kCompleted) return;
    if (!f.morph_failure.empty() || !f.diff_failure.empty()) {
      fail(f, !f.morph_failure.empty() ? f.morph_failure : f.diff_failure);
      return;
    }
    if (f.morph_late || f.diff_late) {
      mark_late(f, f.morph_late ? Stage::kMorph : Stage::kDiff);
      return;
    }
    bool late = false;
    if (!run_stage_or_fail(Stage::kFusion, f, late, [&] { stages_.fuse(f); })) {
      mark_late(f, Stage::kFusion);
    }
  }
  void do_track_and_sink(Frame& f) {
    if (f.ticket.fate == FrameFate::kCompleted) {
      bool late = false;
      if (!run_stage_or_fail(Stage::kTrack, f, late, [&] { stages_.track(f); })) {
        mark_late(f, Stage::kTrack);
      }
    }
    // The one drop point: the frame's fate is final here and counted exactly once.
    switch (f.ticket.fate) {
      case FrameFate::kCompleted: {
        const core::UtcNs now = clock_.now();
        counters_.completed.fetch_add(1, std::memory_order_relaxed);
        counters_.end_to_end.record(now - f.ticket.capture_utc);
        if (!cfg_.sequential) record_service(now - f.ticket.admitted_utc);
        break;
      }
      case FrameFate::kLate:
        counters_.dropped_late.fetch_add(1, std::memory_order_relaxed);
        break;
      case FrameFate::kFailed:
        counters_.failed.fetch_add(1, std::memory_order_relaxed);
        break;
    }
    stages_.sink(f);
    counters_.finished.fetch_add(1, std::memory_order_release);
  }

  void run_all_inline(Frame& f) {
    do_decode(f);
    do_flare(f);
    do_morph(f);
    do_diff(f);
    do_fuse(f);
    do_track_and_sink(f);
  }

  // Moves waiting frames into the graph while fewer than max_in_flight are inside.
  void pump() {
    for (;;) {
      std::int64_t n = in_flight_.load(std::memory_order_acquire);
      if (n >= cfg_.max_in_flight) return;
      if (!in_flight_.compare_exchange_weak(n, n + 1, std::memory_order_acq_rel)) continue;
      Ptr f;
      bool got = false;
      {
        // Sequence numbers must be contiguous in the order frames enter the graph, so the pop
        // and the numbering happen under one small lock (uncontended: producer + completions).
        std::lock_guard<std::mutex> lock(dispatch_mutex_);
        got = input_.try_pop(f);
        if (got) f->ticket.seq = next_seq_++;
      }
      if (!got) {
        in_flight_.fetch_sub(1, std::memory_order_acq_rel);
        // A frame may have arrived between the failed pop and the decrement.
        if (input_.empty()) return;
        continue;
      }
      admit(*f);
      enqueue_for(Stage::kDecode);
      arena_->execute([&] { decode_->try_put(f); });
    }
  }

  void build_graph() {
    // Let TBB run `threads` workers for this arena even though the caller never joins it.
    global_limit_ = std::make_unique<tbb::global_control>(
        tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(cfg_.threads) + 1);
    arena_ = std::make_unique<tbb::task_arena>(cfg_.threads, /*reserved_for_masters=*/0);
    arena_->execute([&] {
      using namespace tbb::flow;
      graph_ = std::make_unique<graph>();
      graph& g = *graph_;
      decode_ = std::make_unique<function_node<Ptr, Ptr>>(g, unlimited, [this](Ptr f) {
        sc(Stage::kDecode).waiting.fetch_sub(1, std::memory_order_relaxed);
        do_decode(*f);
        enqueue_for(Stage::kFlare);
        return f;
      });
      order1_ = std::make_unique<sequencer_node<Ptr>>(
          g, [](const Ptr& f) { return static_cast<std::size_t>(f->ticket.seq); });
      flare_ = std::make_unique<function_node<Ptr, Ptr>>(g, serial, [this](Ptr f) {
        sc(Stage::kFlare).waiting.fetch_sub(1, std::memory_order_relaxed);
        do_flare(*f);
        enqueue_for(Stage::kMorph);
        enqueue_for(Stage::kDiff);
        return f;
      });
      // Each detector keeps per-camera scratch: one frame at a time per detector, while the two
      // detectors (and other stages) overlap.
      morph_ = std::make_unique<function_node<Ptr, Ptr>>(g, serial, [this](Ptr f) {
        sc(Stage::kMorph).waiting.fetch_sub(1, std::memory_order_relaxed);
        do_morph(*f);
        return f;
      });
      diff_ = std::make_unique<function_node<Ptr, Ptr>>(g, serial, [this](Ptr f) {
        sc(Stage::kDiff).waiting.fetch_sub(1, std::memory_order_relaxed);
        do_diff(*f);
        return f;
      });
      auto key = [](const Ptr& f) { return f->ticket.seq; };
      join_ = std::make_unique<Join>(g, key, key);
      fuse_ = std::make_unique<function_node<std::tuple<Ptr, Ptr>, Ptr>>(
          g, unlimited, [this](const std::tuple<Ptr, Ptr>& t) {
            // Both ports carry the same frame; the join is the fusion stage's queue.
            Ptr f = std::get<0>(t);
            do_fuse(*f);
            enqueue_for(Stage::kTrack);
            return f;
          });
      order2_ = std::make_unique<sequencer_node<Ptr>>(
          g, [](const Ptr& f) { return static_cast<std::size_t>(f->ticket.seq); });
      track_ = std::make_unique<function_node<Ptr, continue_msg>>(g, serial, [this](Ptr f) {
        sc(Stage::kTrack).waiting.fetch_sub(1, std::memory_order_relaxed);
        do_track_and_sink(*f);
        f.reset();
        in_flight_.fetch_sub(1, std::memory_order_acq_rel);
        pump();
        return continue_msg();
      });
      make_edge(*decode_, *order1_);
      make_edge(*order1_, *flare_);
      make_edge(*flare_, *morph_);
      make_edge(*flare_, *diff_);
      make_edge(*morph_, input_port<0>(*join_));
      make_edge(*diff_, input_port<1>(*join_));
      make_edge(*join_, *fuse_);
      make_edge(*fuse_, *order2_);
      make_edge(*order2_, *track_);
    });
  }

  PipelineConfig cfg_;
  PipelineStages<Payload> stages_;
  const core::Clock& clock_;
  PipelineCounters counters_;

  BoundedQueue<Ptr> input_;
  std::atomic<std::int64_t> in_flight_{0};
  std::mutex dispatch_mutex_;
  std::uint64_t next_seq_ = 0;  // guarded by dispatch_mutex_ (threaded) / caller (sequential)

  std::unique_ptr<tbb::global_control> global_limit_;
  std::unique_ptr<tbb::task_arena> arena_;
  // Destroyed before the arena (declared after it): nodes first, then the graph.
  std::unique_ptr<tbb::flow::graph> graph_;
  std::unique_ptr<tbb::flow::function_node<Ptr, Ptr>> decode_, flare_, morph_, diff_;
  std::unique_ptr<tbb::flow::sequencer_node<Ptr>> order1_, order2_;
  std::unique_ptr<Join> join_;
  std::unique_ptr<tbb::flow::function_node<std::tuple<Ptr, Ptr>, Ptr>> fuse_;
  std::unique_ptr<tbb::flow::function_node<Ptr, tbb::flow::continue_msg>> track_;
};

}  // namespace aotrack::runtime
