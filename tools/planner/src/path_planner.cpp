#include "boomgov/planner/path_planner.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <sstream>

#include <ompl/base/PlannerData.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/terminationconditions/IterationTerminationCondition.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace boomgov::planner {
namespace {

// Motions checked exactly against the convex constraints (not at a resolution): a planner's
// straight segment is valid iff the JointSpaceMap says so.
class ExactMotionValidator final : public ob::MotionValidator {
 public:
  ExactMotionValidator(const ob::SpaceInformationPtr& si, const JointSpaceMap& map) : ob::MotionValidator(si), map_(map) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = map_.segment_valid(point(s1), point(s2));
    (ok ? valid_ : invalid_)++;
    return ok;
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last_valid) const override {
    const double f = map_.valid_fraction(point(s1), point(s2));
    const bool ok = f >= 1.0;
    (ok ? valid_ : invalid_)++;
    if (!ok) {
      last_valid.second = std::max(f, 0.0);
      if (last_valid.first != nullptr) si_->getStateSpace()->interpolate(s1, s2, last_valid.second, last_valid.first);
    }
    return ok;
  }
  static Vector2 point(const ob::State* s) {
    const auto* r = s->as<ob::RealVectorStateSpace::StateType>();
    return {r->values[0], r->values[1]};
  }

 private:
  const JointSpaceMap& map_;
};

// PRM* grows its roadmap in a second thread and alternates growing and expanding on a clock, so
// its solve() is not reproducible. Here the roadmap is grown alone to a milestone count, solve()
// only adds the start and the goal (its termination condition is met as soon as both are in),
// and the best path is read from the roadmap afterwards.
class ReproduciblePrmStar final : public og::PRMstar {
 public:
  using og::PRMstar::PRMstar;
  ob::PlannerStatus plan(unsigned long milestones, double time_limit) {
    setup();
    ob::PlannerTerminationCondition grown([this, milestones] { return milestoneCount() >= milestones; });
    growRoadmap(time_limit > 0.0 ? ob::plannerOrTerminationCondition(grown, ob::timedPlannerTerminationCondition(time_limit)) : grown);
    const unsigned long with_ends = milestoneCount() + 2;
    solve(ob::PlannerTerminationCondition([this, with_ends] { return milestoneCount() >= with_ends; }));
    best_ = nullptr;
    if (!maybeConstructSolution(startM_, goalM_, best_) && best_ == nullptr) return ob::PlannerStatus::TIMEOUT;
    return ob::PlannerStatus::EXACT_SOLUTION;
  }
  ob::PathPtr best() const { return best_; }

 private:
  ob::PathPtr best_;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

LegPlan plan_leg(const Artifact& artifact, const PlanRequest& request, const Vector2& start, const Vector2& goal) {
  const auto t0 = std::chrono::steady_clock::now();
  LegPlan leg;
  leg.start = start;
  leg.goal = goal;
  // The clearance asked for, lowered on this leg where the start or the goal lies closer to a
  // constraint than that (the governor's own references may sit that close).
  JointSpaceOptions options = request.map;
  {
    const JointSpaceMap plain(artifact, {0.0, request.map.true_images, request.map.image_step});
    options.clearance = std::min(options.clearance, 0.99 * std::min(plain.clearance(start), plain.clearance(goal)));
    options.clearance = std::max(options.clearance, 0.0);
  }
  leg.clearance = options.clearance;
  const JointSpaceMap map(artifact, options);

  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, map.bounds().theta3_min);
  bounds.setHigh(0, map.bounds().theta3_max);
  bounds.setLow(1, map.bounds().theta4_min);
  bounds.setHigh(1, map.bounds().theta4_max);
  space->setBounds(bounds);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([&map](const ob::State* s) { return map.valid(ExactMotionValidator::point(s)); });
  si->setMotionValidator(std::make_shared<ExactMotionValidator>(si, map));
  si->setup();

  if (!map.valid(start) || !map.valid(goal)) {
    leg.status = map.valid(start) ? "Invalid goal" : "Invalid start";
    leg.seconds = seconds_since(t0);
    return leg;
  }
  ob::ScopedState<ob::RealVectorStateSpace> s(space), g(space);
  s[0] = start(0);
  s[1] = start(1);
  g[0] = goal(0);
  g[1] = goal(1);
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(s, g, 1e-9);
  auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
  objective->setCostThreshold(ob::Cost(0.0));  // never satisfied: optimising planners use every iteration
  pdef->setOptimizationObjective(objective);

  ob::PlannerPtr planner;
  switch (request.planner) {
    case PlannerKind::rrtstar: planner = std::make_shared<og::RRTstar>(si); break;
    case PlannerKind::prmstar: planner = std::make_shared<ReproduciblePrmStar>(si); break;
    case PlannerKind::bitstar: planner = std::make_shared<og::BITstar>(si); break;
    case PlannerKind::rrtconnect: planner = std::make_shared<og::RRTConnect>(si); break;
  }
  planner->setProblemDefinition(pdef);
  planner->setup();

  ob::PlannerStatus status;
  ob::PathPtr solution;
  if (request.planner == PlannerKind::prmstar) {
    auto* prm = static_cast<ReproduciblePrmStar*>(planner.get());
    status = prm->plan(static_cast<unsigned long>(request.iterations), request.time_limit);
    solution = prm->best();
  } else {
    ob::IterationTerminationCondition iterations(static_cast<unsigned>(request.iterations));
    ob::PlannerTerminationCondition ptc = iterations;
    if (request.time_limit > 0.0) ptc = ob::plannerOrTerminationCondition(ptc, ob::timedPlannerTerminationCondition(request.time_limit));
    status = planner->solve(ptc);
    if (pdef->hasExactSolution()) solution = pdef->getSolutionPath();
  }
  leg.status = status.asString();
  {
    ob::PlannerData data(si);
    planner->getPlannerData(data);
    leg.graph_states = static_cast<long>(data.numVertices());
  }
  if (solution != nullptr) {
    og::PathGeometric path(*solution->as<og::PathGeometric>());
    leg.raw_length = path.length();
    if (request.simplify) {
      og::PathSimplifier simplifier(si);
      simplifier.reduceVertices(path);
      simplifier.shortcutPath(path);
      simplifier.reduceVertices(path);
    }
    for (std::size_t i = 0; i < path.getStateCount(); ++i) leg.waypoints.push_back(ExactMotionValidator::point(path.getState(i)));
    // The ends exactly as asked (the governors select a leg by its target).
    leg.waypoints.front() = start;
    leg.waypoints.back() = goal;
    leg.solved = true;
    for (std::size_t i = 0; i + 1 < leg.waypoints.size(); ++i) {
      leg.solved = leg.solved && map.segment_valid(leg.waypoints[i], leg.waypoints[i + 1]);
      leg.length += (leg.waypoints[i + 1] - leg.waypoints[i]).norm();
    }
    if (!leg.solved) leg.status = "path failed the exact segment check";
  }
  leg.seconds = seconds_since(t0);
  return leg;
}

std::string serialize(const ScenarioPlan& plan) {
  std::ostringstream out;
  out.precision(17);
  out << plan.legs.size() << "\n";
  for (const LegPlan& l : plan.legs) {
    out << l.solved << " " << l.raw_length << " " << l.length << " " << l.clearance << " " << l.seconds << " "
        << l.graph_states << " " << l.waypoints.size() << "\n";
    out << l.status << "\n";
    for (const Vector2& w : l.waypoints) out << w(0) << " " << w(1) << "\n";
  }
  return out.str();
}

bool deserialize(const std::string& text, ScenarioPlan& plan) {
  std::istringstream in(text);
  std::size_t legs = 0;
  if (!(in >> legs) || legs != plan.legs.size()) return false;
  for (LegPlan& l : plan.legs) {
    std::size_t points = 0;
    if (!(in >> l.solved >> l.raw_length >> l.length >> l.clearance >> l.seconds >> l.graph_states >> points)) return false;
    in.ignore(1);
    std::getline(in, l.status);
    l.waypoints.resize(points);
    for (Vector2& w : l.waypoints)
      if (!(in >> w(0) >> w(1))) return false;
  }
  return true;
}

}  // namespace

const char* to_string(PlannerKind kind) {
  switch (kind) {
    case PlannerKind::rrtstar: return "rrtstar";
    case PlannerKind::prmstar: return "prmstar";
    case PlannerKind::bitstar: return "bitstar";
    case PlannerKind::rrtconnect: return "rrtconnect";
  }
  return "unknown";
}

bool parse_planner(const std::string& name, PlannerKind& kind) {
  for (PlannerKind k : all_planners())
    if (name == to_string(k)) {
      kind = k;
      return true;
    }
  return false;
}

std::string ompl_planner_name(PlannerKind kind) {
  switch (kind) {
    case PlannerKind::rrtstar: return "geometric_RRTstar";
    case PlannerKind::prmstar: return "geometric_PRMstar";
    case PlannerKind::bitstar: return "geometric_BITstar";
    case PlannerKind::rrtconnect: return "geometric_RRTConnect";
  }
  return "unknown";
}

const std::vector<PlannerKind>& all_planners() {
  static const std::vector<PlannerKind> kinds{PlannerKind::rrtstar, PlannerKind::prmstar, PlannerKind::bitstar,
                                              PlannerKind::rrtconnect};
  return kinds;
}

ScenarioPlan plan_scenario(const Artifact& artifact, const Scenario& scenario, const PlanRequest& request) {
  ScenarioPlan plan;
  plan.request = request;
  Vector2 from(scenario.initial_state(2), scenario.initial_state(3));
  for (const ReferenceCommand& r : scenario.references) {
    LegPlan leg;
    leg.start = from;
    leg.goal = r.target;
    plan.legs.push_back(leg);
    from = r.target;
  }
  const auto t0 = std::chrono::steady_clock::now();
  int channel[2];
  if (pipe(channel) != 0) {
    plan.error = "cannot create a pipe for the planning process";
    return plan;
  }
  std::fflush(nullptr);
  const pid_t child = fork();
  if (child < 0) {
    close(channel[0]);
    close(channel[1]);
    plan.error = "cannot fork the planning process";
    return plan;
  }
  if (child == 0) {
    // The child: a fresh OMPL seed, the legs in order, the result down the pipe.
    close(channel[0]);
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    ompl::RNG::setSeed(request.seed);
    ScenarioPlan result = plan;
    for (LegPlan& leg : result.legs) leg = plan_leg(artifact, request, leg.start, leg.goal);
    const std::string text = serialize(result);
    std::size_t written = 0;
    while (written < text.size()) {
      const ssize_t n = write(channel[1], text.data() + written, text.size() - written);
      if (n <= 0) _exit(3);
      written += static_cast<std::size_t>(n);
    }
    close(channel[1]);
    _exit(0);
  }
  close(channel[1]);
  std::string text;
  char buffer[65536];
  for (ssize_t n; (n = read(channel[0], buffer, sizeof buffer)) != 0;) {
    if (n < 0) break;
    text.append(buffer, static_cast<std::size_t>(n));
  }
  close(channel[0]);
  int status = 0;
  waitpid(child, &status, 0);
  plan.seconds = seconds_since(t0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || !deserialize(text, plan)) {
    plan.error = "the planning process failed (" +
                 (WIFSIGNALED(status) ? "signal " + std::to_string(WTERMSIG(status)) : "exit " + std::to_string(WEXITSTATUS(status))) + ")";
    return plan;
  }
  plan.solved = !plan.legs.empty();
  for (std::size_t i = 0; i < plan.legs.size(); ++i)
    if (!plan.legs[i].solved) {
      plan.solved = false;
      if (plan.error.empty())
        plan.error = "leg " + std::to_string(i + 1) + ": " + plan.legs[i].status;
    }
  return plan;
}

std::vector<PlannedLeg> planned_legs(const ScenarioPlan& plan) {
  std::vector<PlannedLeg> legs;
  for (const LegPlan& l : plan.legs) legs.push_back({l.goal, ReferencePath(l.waypoints), TimingLaw{}});
  return legs;
}

}  // namespace boomgov::planner
