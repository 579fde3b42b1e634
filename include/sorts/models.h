// The project's real evaluators for the planner core, backed by the committed
// artefacts (config/cost_map.bin, config/reference_paths.csv):
//
//  CostMapValueModel   v(s)  = the cost map's visit frequency of the state's cell
//  PathReferenceModel  p_r   = a kernel over the L2 distance between each
//                              primitive's future and the agent's reference path
//
// Plain C++, no ROS types; both keep references to their data (it must
// outlive them) and do not allocate per call.
#pragma once

#include <unordered_map>
#include <vector>

#include "sorts/airport.h"
#include "sorts/cost_map.h"
#include "sorts/evaluators.h"
#include "sorts/reference_path.h"

namespace sorts {

// v(s) from the traffic cost map: in [0, 1], 0 outside the grid / bands and
// for NaN input (CostMap::lookup's contract), so states where traffic never
// flies are worth nothing and the planner's terminal values (goal 2, loss of
// separation -1) keep their meaning.
class CostMapValueModel : public ValueModel {
 public:
  explicit CostMapValueModel(const CostMap& map) : map_(map) {}
  double value(const Eigen::Vector3d& position, double heading, int wind_sign) const override {
    return map_.lookup(position.x(), position.y(), position.z(), heading, wind_sign);
  }

 private:
  const CostMap& map_;
};

// p_r(s, a) proportional to exp(-(d_a - d_min) / T) over the mover's
// primitives, where d_a is mean_aligned_distance: the mean 3D distance [m]
// between primitive a's 20 samples and the reference path walked in step from
// the start's closest point (so flying the path backwards, or cutting across
// it, scores badly, unlike a plain closest-point distance).
//
// Kernel and temperature: a Laplace (exponential) kernel rather than a
// Gaussian, because the distances of neighbouring primitives grow roughly
// linearly with their bank / vertical-rate step, so exp(-d/T) gives every
// step the same likelihood ratio however far the aircraft is from the path;
// a Gaussian would be flat near the path and vanishing far from it.
// T = 100 m by default: at 80 kt the mean offset of the 2-degree-bank
// neighbour of a path-following primitive is about 25 m (p ratio 0.8), the
// 7-degree one about 80 m (0.45), the 15-degree one about 170 m (0.18) and
// the 30-degree one about 350 m (0.03); one 250 fpm vertical-rate step is
// about 13 m. So p_r prefers following the path clearly but keeps gentle
// corrections likely, which is what c2 R needs to steer without drowning out
// Q. Subtracting d_min makes the result independent of how far the aircraft
// is from its path (only the differences between primitives matter).
//
// Which path: the one assigned to the agent's id (set_agent_path: the ego's
// arrival path from its runway and entry direction, or its departure path
// from its runway to its exit direction), otherwise the path of the agent's
// kind (AgentKey::kind: arrival paths for arrivals, departure paths for
// departures) and goal runway that passes closest to its current position
// (other aircraft: their entry or exit direction is unknown, the nearest
// such path is the most plausible one they fly).
//
// Phase: with an airport, an aircraft whose closest point on its arrival
// path lies within the last circuit_zone metres of it (base and final, and
// past its end: a missed landing, a go-around over the runway) is guided by
// the runway's pattern circuit instead (sorts/pattern_circuit.h): led on
// around the pattern to a final on the glide path, rather than back to the
// path's last point. (Once a go-around has flown the crosswind onto the
// downwind its closest point may lie farther up the arrival path again,
// whose downwind then guides it.)
class PathReferenceModel : public ReferenceModel {
 public:
  static constexpr double kDefaultTemperature = 100.0;  // [m]
  static constexpr double kDefaultCircuitZone = 2500.0;  // [m] of an arrival path's end
  // What the planner node flies with (~reference/vertical_weight): a pilot holds
  // pattern altitude within 100 ft and the glide path tighter still, but strays
  // 300 m sideways at ease. The model itself defaults to 1 (plain 3D distance).
  static constexpr double kPilotVerticalWeight = 4.0;
  // And its kernel temperature near the runway (~reference/circuit_temperature_m) [m].
  static constexpr double kPilotCircuitTemperature = 50.0;
  // And its roll-out time near the runway (~reference/circuit_rollout_s) [s]:
  // the planner node's decision period.
  static constexpr double kPilotCircuitRollout = 10.0;
  // And on final (~reference/final_temperature_m) [m].
  static constexpr double kPilotFinalTemperature = 25.0;
  static constexpr double kFinalCorridor = 250.0;  // [m] from the circuit's final
  // progress() discounts the share of the path flown by exp(-distance / this):
  // an aircraft 2 km off its path is worth about a third of what the same
  // point on the path is (a departure's value must fall as it strays, or
  // cutting straight across towards the path's end would score like flying
  // it). 2 km is the pattern's scale (downwind 1.4 km out, 2 km entry leg).
  static constexpr double kProgressDistanceScale = 2000.0;  // [m]

  // Throws std::invalid_argument for a non-positive or non-finite temperature.
  PathReferenceModel(const ReferencePathSet& paths, double temperature = kDefaultTemperature);
  // With the runways' pattern circuits (see above); circuit_zone 0: never.
  PathReferenceModel(const ReferencePathSet& paths, const Airport& airport, double temperature = kDefaultTemperature,
                     double circuit_zone = kDefaultCircuitZone);
  // How much more an altitude error counts than a horizontal one in d_a
  // (mean_aligned_distance's vertical_weight); 1 by default. Throws
  // std::invalid_argument for a non-positive or non-finite weight.
  void set_vertical_weight(double weight);
  // The kernel temperature while the circuit guides (base, final, after a
  // missed landing); the general temperature until set. Throws
  // std::invalid_argument like set_temperature.
  void set_circuit_temperature(double temperature);
  double circuit_temperature() const { return circuit_temperature_; }
  double vertical_weight() const { return vertical_weight_; }
  // While the circuit guides, each primitive is scored as it is flown: the
  // caller re-plans after `seconds` (its decision period, half a primitive),
  // so past that time the primitive's samples are replaced by a wings-level
  // roll-out along its last chord (same speed and vertical rate, so the same
  // arc lengths). A primitive scored whole fits the path only if all its 20 s
  // do: 785 m out on final and 89 m off the centreline, p_r liked best the
  // 2 deg bank that reaches the centreline at 20 s, too late once only 10 s
  // of it are flown before the funnel narrows; scored as flown, the 7 deg
  // correction (#14, gtest). 0: off (the paper: whole primitives). Throws
  // std::invalid_argument for a negative or non-finite time.
  void set_circuit_rollout(double seconds);
  // The kernel temperature on final: while the circuit guides and the
  // aircraft is within kFinalCorridor of the circuit's straight final (or of
  // the runway past the threshold), where the landing funnel is 30-110 m
  // wide; the circuit temperature until set. Throws std::invalid_argument
  // like set_temperature.
  void set_final_temperature(double temperature);
  double final_temperature() const { return final_temperature_ > 0.0 ? final_temperature_ : circuit_temperature_; }
  double circuit_rollout() const { return circuit_rollout_; }

  // The path (index into the set) an agent follows; throws
  // std::out_of_range for an index outside the set.
  void set_agent_path(int agent_id, int path_index);
  void clear_agent_paths() { by_agent_.clear(); }
  double temperature() const { return temperature_; }
  void set_temperature(double temperature);

  // The path index used for `agent` at `position`, -1 when there is none
  // (no assignment and no path of its kind for its goal runway).
  int path_for(const AgentKey& agent, const Eigen::Vector3d& position) const;

  // Throws std::out_of_range when the agent has no path (see path_for).
  void distribution(const AgentKey& agent, const Pose& start, const SuccessorTrajectories& successors,
                    Eigen::Ref<Eigen::ArrayXd> out) const override;
  // The path that guides `agent` at `position`: its (arrival or departure)
  // path, or, for arrivals, its runway's circuit in the circuit zone (nullptr
  // when it has none).
  const ReferencePath* guiding_path(const AgentKey& agent, const Eigen::Vector3d& position) const;
  // (arc length of the closest point of path_for's path / its length) *
  // exp(-distance to it / kProgressDistanceScale): in [0, 1], NaN when the
  // agent has no path.
  double progress(const AgentKey& agent, const Eigen::Vector3d& position) const override;

 private:
  // path_for, and (when on_it is given) where `position` projects onto that path.
  int path_and_projection(const AgentKey& agent, const Eigen::Vector3d& position, PathProjection* on_it) const;
  const ReferencePathSet& paths_;
  std::vector<ReferencePath> circuits_;  // per runway index; empty without an airport
  double circuit_zone_ = 0.0;
  double vertical_weight_ = 1.0;
  double circuit_temperature_ = kDefaultTemperature;
  double circuit_rollout_ = 0.0;
  double final_temperature_ = 0.0;  // 0: unset (the circuit temperature)
  // Per runway: the circuit arc lengths of its straight final [from, length]
  // and of the runway past the threshold [0, to].
  std::vector<double> final_from_, touchdown_to_;
  double temperature_;
  // The rolled-out successors (set_circuit_rollout): sized on first use and
  // reused, so scoring allocates nothing per node. The planner is single-threaded.
  mutable SuccessorTrajectories rolled_;
  std::unordered_map<int, int> by_agent_;
};

}  // namespace sorts
