#pragma once
// FindStableConfigs (Alg. 1 BuildOperationGraph line 3): the candidates of Q_s that are stable
// (and accessible) for one operation, naive (Alg. 2) or containment-based (Alg. 3).
//
// The stability check is a callback (candidate index -> Verdict), so the algorithms know nothing
// of the solver; make_stability_verdict() below wires in check_stability() (Eq. 2).
//
// All strategies return the same set provided the verdicts respect containment (Def. 1 is sound)
// and no solve fails numerically. A numerical failure marks that one candidate "not stable" and
// propagates nothing (neither activating nor blocking); under containment a failed candidate can
// still be activated by a stable one it contains (and then counts as stable).

#include <cstdint>
#include <functional>
#include <vector>

#include "holdfast/model/task.hpp"
#include "holdfast/plan/candidate.hpp"
#include "holdfast/plan/containment.hpp"
#include "holdfast/plan/stability.hpp"

namespace holdfast {

enum class Verdict { stable, unstable, failed };

/// Stability of one candidate (index into Q_s) for the operation at hand.
using VerdictFn = std::function<Verdict(int candidate)>;

enum class FindStableMethod {
  naive,        ///< Alg. 2: one solve per (accessible) candidate
  containment,  ///< Alg. 3: activating (Property 1) and blocking (Property 2) properties
};

/// Which undecided candidate Alg. 3 solves next (line 4).
enum class PickOrder {
  random,  ///< the paper's: uniformly at random (seeded), via a seeded permutation
  middle,  ///< the median undecided candidate of a linear extension of ⊆ (by number of contained
           ///< candidates): a bisection along a single chain; poor on wide posets (measured)
  walk,  ///< toward the stable/unstable boundary: the next candidate is drawn among the undecided
         ///< relatives on the other side of the last verdict (the contained ones after "stable",
         ///< the containers after "unstable"), or among all undecided ones when there are none;
         ///< of `walk_samples` such draws (seeded), the one with the largest expected number of
         ///< candidates decided, p (#undecided containers) + (1 - p) (#undecided contained),
         ///< p = the smoothed fraction of stable verdicts so far. Fewest solves (measured).
};

[[nodiscard]] const char* to_string(FindStableMethod method);
[[nodiscard]] const char* to_string(PickOrder order);

struct FindStableSettings {
  FindStableMethod method = FindStableMethod::containment;
  PickOrder pick = PickOrder::walk;
  std::uint64_t seed = 1;  ///< for PickOrder::random and PickOrder::walk
  int walk_samples = 4;    ///< draws per pick of PickOrder::walk (>= 1)
};

/// The column of one operation.
struct StableSet {
  NodeSet stable;            ///< stable AND accessible candidates
  std::vector<int> indices;  ///< the same, sorted
  int solves = 0;            ///< calls of the verdict callback
  int activated = 0;         ///< decided stable by Property 1 without a solve
  int blocked = 0;           ///< decided unstable by Property 2 without a solve
  int failures = 0;          ///< verdicts that failed numerically
};

/// Scratch memory of find_stable_configs (sized on first use; reuse it across operations so the
/// loop does not allocate).
struct FindStableWorkspace {
  NodeSet undecided, scratch, relatives, pool;
  std::vector<int> order, position, fenwick;
};

/// Alg. 2 / Alg. 3 for one operation over n candidates.
/// `graph`: the containment graph of the same candidates (required for the containment method,
/// ignored by naive; must have size n). `accessible`: nullptr = every candidate is accessible;
/// otherwise a set of size n — an inaccessible candidate is never in the result and never
/// solved. Throws std::invalid_argument on size mismatches.
[[nodiscard]] StableSet find_stable_configs(int n, const VerdictFn& verdict,
                                            const ContainmentGraph* graph,
                                            const NodeSet* accessible,
                                            const FindStableSettings& settings,
                                            FindStableWorkspace& workspace);

/// The fewest candidates whose verdicts decide a whole column, given its truth `stable` (a
/// subset of `accessible`; nullptr = all accessible): one per class of mutually contained
/// candidates among the minimal stable ones and one per class among the maximal unstable ones
/// (the class's lowest index). Nothing decides those without a solve (no stable candidate lies
/// strictly below a minimal stable one, Property 1; no unstable one strictly above a maximal
/// unstable one, Property 2), and their verdicts decide every other candidate: count() is the
/// fewest solves ANY pick order of Alg. 3 needs, which an oracle order reaches. A yardstick for
/// pick orders (holdfast bench), not part of planning. O(n^2/64).
[[nodiscard]] NodeSet deciding_candidates(const NodeSet& stable, const ContainmentGraph& graph,
                                          const NodeSet* accessible);

/// Stability of (candidate, operation).
using OperationVerdictFn = std::function<Verdict(int candidate, int operation)>;

/// All columns of the operation graph: find_stable_configs for operations 0..m-1.
/// `accessible_per_operation`: empty = all accessible; else m sets of size n. For the random
/// pick order, operation i uses seed settings.seed + i.
[[nodiscard]] std::vector<StableSet> find_stable_columns(
    int n, int m, const OperationVerdictFn& verdict, const ContainmentGraph* graph,
    const std::vector<NodeSet>& accessible_per_operation, const FindStableSettings& settings);

/// The same with the columns shared out among `threads` threads (operation k to thread
/// k mod threads), each with its own verdict from `make_verdict` (an OperationVerdictFn is not
/// thread-safe). The columns are those of one thread, in the same order, whatever `threads`.
/// Throws std::invalid_argument for threads < 1.
[[nodiscard]] std::vector<StableSet> find_stable_columns(
    int n, int m, const std::function<OperationVerdictFn()>& make_verdict,
    const ContainmentGraph* graph, const std::vector<NodeSet>& accessible_per_operation,
    const FindStableSettings& settings, int threads);

/// Builds an OperationVerdictFn from candidates, the object's faces and mass and the task's
/// operations (only wrench_tool and T_object_tool are read),
/// using check_stability (verdict only). The returned callable keeps references to all arguments
/// (they must outlive it) and owns a problem buffer and a StabilityWorkspace: one callable per
/// thread.
[[nodiscard]] OperationVerdictFn make_stability_verdict(
    const std::vector<Candidate>& candidates, const std::vector<BoxFace>& faces_object,
    const ObjectMass& mass, const std::vector<Operation>& operations,
    const StabilitySettings& settings);

}  // namespace holdfast
