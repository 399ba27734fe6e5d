// `pgcd-run --html FILE`: one self-contained HTML page (inline canvas drawing and JavaScript, nothing
// fetched) that animates a run: a top view (x right, y up) and a side view (x right, z up) on one scale in
// metres, as `pgcd-mc --svg` draws them (geometry/svg.h: the same palette in declaration order for the
// processes' own footprints, obstacles hatched grey), with a time slider, play/pause, the current time,
// what each process is doing, and the run's violations (time, check, message; the components involved
// outlined in red at that moment, red ticks on the time line).
//
// The recorder is fed by the simulator's SampleSink. It keeps every sample's state and, when the page is
// made, evaluates the own footprints and obstacles (geometry::ModelEvaluator, placed as the monitor places
// them) at the kept samples and projects them to the two views: a polytope as the 2D convex hull of its
// projected vertices, a curved shape through points on its boundary (circles of kCircleSides points, the
// silhouettes of spheres and half spheres), a union part by part, a ring or sector as kCircleSides
// angular pieces per turn. Coordinates are rounded to 4 decimals.
//
// The kept samples, one frame each: every sample when there are at most kMaxFrames; otherwise every
// stride-th one (stride = ceil(samples / kMaxFrames)), the last one, and every sample at a violation's
// time (|t - violation t| <= 1e-9, else the sample nearest to it); and one frame for each violation at
// whose time no sample was recorded, drawn from the state the violation records (frames()). The page
// records their number as `data-frames="N"` on its <body>, and each frame is one `{"t":` object in its data. A component whose
// pictures are the same at every kept sample (an obstacle that does not move) is drawn once; a component
// whose pictures did not change since the previous frame is written as 0 (the previous one).
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "pgcd/frontend/model_check.h"
#include "pgcd/geometry/model_state.h"
#include "pgcd/runtime/simulation.h"

namespace pgcd::runtime {

class HtmlRecorder {
 public:
  static constexpr std::size_t kMaxFrames = 2000;
  static constexpr int kCircleSides = 24;

  // `info` must outlive the recorder.
  explicit HtmlRecorder(const frontend::ModelInfo& info);

  // One sample of the run (the SampleSink's arguments).
  void sample(double t, const geometry::StateValues& state);

  // The page, for the run `result` whose samples were recorded; `title` names the model.
  std::string page(const SimulationResult& result, const std::string& title) const;

  // The indices of the recorded samples that become frames (see above), in order.
  std::vector<std::size_t> kept_samples(const SimulationResult& result) const;

  // The page's frames, in time order: the kept samples, and one frame for each violation at whose time no
  // sample was recorded (a post judged at a motion's end after the last sample), drawn from the state
  // the violation records.
  struct Frame {
    double t = 0;
    std::size_t sample = 0;                // the recorded sample, when `violation` is null
    const Violation* violation = nullptr;  // a violation's own moment
  };
  std::vector<Frame> frames(const SimulationResult& result) const;

  std::size_t samples() const { return times_.size(); }

 private:
  geometry::StateValues state_at(std::size_t i) const;

  const frontend::ModelInfo& info_;
  std::vector<double> times_;
  std::vector<std::string> keys_;                   // the state's variables, from the first sample
  std::vector<double> values_;                      // keys_.size() per sample, when a sample has keys_
  std::vector<std::size_t> offset_;                 // per sample: index into values_, or npos (then in other_)
  std::map<std::size_t, geometry::StateValues> other_;  // the samples whose variables differ from keys_
};

}  // namespace pgcd::runtime
