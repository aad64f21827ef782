#include "NewtonSolver.h"

#include "BlockCholesky.h"
#include "ConjugateGradient.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace strainmorph
{
namespace
{
/// Factorizes the assembled tangent; true when it is numerically positive definite.
bool factorizePositiveDefinite(NewtonWorkspace& workspace)
{
  return workspace.factorization->factorize(workspace.pattern.matrix);
}

/// Adds shift to the diagonal of the assembled lower-triangular tangent.
void shiftDiagonal(TangentPattern& pattern, double shift)
{
  for (int col = 0; col < pattern.matrix.cols(); ++col)
  {
    pattern.matrix.coeffRef(col, col) += shift;
  }
}

/// Factorizes a positive definite tangent at V, whose exact tangent workspace.pattern holds:
/// the exact one when it is, else the projected one, shifted if need be (pattern then holds
/// that). Returns whether projection was used; workspace.factorizationValid tells success.
bool factorizeTangent(const StrainTarget& target, const Points& V, NewtonWorkspace& workspace)
{
  workspace.factorizationValid = factorizePositiveDefinite(workspace);
  workspace.factorizationProjected = !workspace.factorizationValid;
  // The first factorization has split the dofs for its two threads (or not): the cells follow.
  if (workspace.helper && !workspace.cellPartition.helper && workspace.factorization->threads() == 2)
  {
    workspace.cellPartition = partitionCells(target.geometry->cells, workspace.dofs,
      workspace.factorization->unknownParts(), workspace.helper.get());
  }
  if (workspace.factorizationValid)
  {
    return false;
  }
  evaluateObjective(target, V, workspace.dofs, nullptr, TangentKind::Projected, &workspace.pattern,
    &workspace.cellPartition);
  double meanDiagonal = workspace.pattern.matrix.diagonal().cwiseAbs().mean();
  double shift = 1e-12 * (meanDiagonal > 0.0 ? meanDiagonal : 1.0);
  while (!(workspace.factorizationValid = factorizePositiveDefinite(workspace)) &&
    std::isfinite(shift))
  {
    shiftDiagonal(workspace.pattern, shift);
    shift *= 100.0;
  }
  return true;
}

/// The vertices (0 .. vertexCount - 1) of cells in a fill-reducing order (approximate minimum
/// degree on the graph of the vertices that share a cell).
std::vector<int> fillReducingVertexOrder(const Cells& cells, Eigen::Index vertexCount)
{
  std::vector<Eigen::Triplet<double>> edges;
  for (Eigen::Index c = 0; c < cells.rows(); ++c)
  {
    const int n = cellSize(cells, c);
    for (int i = 0; i < n; ++i)
    {
      for (int j = 0; j < n; ++j)
      {
        if (cells(c, i) >= cells(c, j))
        {
          edges.emplace_back(cells(c, i), cells(c, j), 1.0);
        }
      }
    }
  }
  Eigen::SparseMatrix<double> graph(vertexCount, vertexCount);
  graph.setFromTriplets(edges.begin(), edges.end());
  const std::vector<int> position = fillReducingOrder(graph);
  std::vector<int> vertexAt(position.size());
  for (size_t v = 0; v < position.size(); ++v)
  {
    vertexAt[position[v]] = static_cast<int>(v);
  }
  return vertexAt;
}

/// V + alpha * step over the free dofs.
void applyStep(const Points& V, const Eigen::VectorXd& step, double alpha, const DofMap& dofs,
  Points& result)
{
  result = V;
  double* values = result.data();
  for (size_t d = 0; d < dofs.reduced.size(); ++d)
  {
    if (dofs.reduced[d] >= 0)
    {
      values[d] += alpha * step(dofs.reduced[d]);
    }
  }
}

/// A fresh factorization for workspace (its dofs set), with a helper thread when threads
/// allow one and the mesh is large enough for the factorization to use it.
void attachFactorization(NewtonWorkspace& workspace, int threads)
{
  const Eigen::Index vertexCount = static_cast<Eigen::Index>(workspace.dofs.reduced.size() / 2);
  workspace.factorization.reset(); // before the helper it may use
  workspace.helper = threads >= 2 && vertexCount >= BlockCholesky::twoThreadBlocks
    ? std::make_unique<HelperThread>()
    : nullptr;
  workspace.factorization =
    std::make_unique<SparseCholesky>(pairedSlots(workspace.dofs), workspace.helper.get());
  workspace.cellPartition = CellPartition();
}
} // namespace

NewtonWorkspace makeNewtonWorkspace(const Cells& cells, Eigen::Index vertexCount,
  const std::vector<int>& fixedDofs, int threads)
{
  NewtonWorkspace workspace;
  workspace.dofs = makeDofMap(vertexCount, fixedDofs);
  // The vertices are put in a fill-reducing order once, and their free dofs numbered in it, x
  // before y: every factorization keeps it, in 2 x 2 blocks.
  const std::vector<int> vertexAt = fillReducingVertexOrder(cells, vertexCount);
  int next = 0;
  for (const int v : vertexAt)
  {
    for (int axis = 0; axis < 2; ++axis)
    {
      int& dof = workspace.dofs.reduced[2 * v + axis];
      dof = dof < 0 ? dof : next++;
    }
  }
  workspace.pattern = analyseTangentPattern(cells, workspace.dofs);
  attachFactorization(workspace, threads);
  return workspace;
}

NewtonWorkspace workspaceLike(const NewtonWorkspace& like, int threads)
{
  NewtonWorkspace workspace;
  workspace.dofs = like.dofs;
  workspace.pattern = like.pattern;
  attachFactorization(workspace, threads);
  return workspace;
}

void forgetEarlierSolves(NewtonWorkspace& workspace)
{
  workspace.factorizationValid = false;
  workspace.convergence = ConvergenceModel();
}

NewtonResult solveNewton(const StrainTarget& target, const NewtonOptions& options,
  NewtonWorkspace& workspace, Points& V)
{
  constexpr double armijo = 1e-4;
  constexpr int maximumHalvings = 40;
  constexpr double shortStep = 1.0 / 64.0;
  constexpr int maximumShortSteps = 5;
  constexpr double maximumExpansion = 1024.0;
  int shortSteps = 0;
  const Cells& cells = target.geometry->cells;
  const DofMap& dofs = workspace.dofs;
  TangentPattern& pattern = workspace.pattern;
  // Evaluations run on two threads once the first factorization has split the cells.
  const CellPartition* partition = &workspace.cellPartition;
  ConjugateGradientOptions iterative;
  iterative.relativeTolerance = options.iterativeTolerance;
  // Below a tenth of the tolerance the step's error no longer matters: the step that ends the
  // solve is below the tolerance itself.
  iterative.absoluteTolerance = 0.1 * options.stepTolerance;
  iterative.maximumIterations = options.maximumIterativeSteps;
  NewtonResult result;
  Eigen::VectorXd gradient;
  Eigen::VectorXd trialGradient;
  Eigen::VectorXd step;
  Points trial;
  Points expanded;
  // pattern.matrix holds the exact tangent at V when tangentAtV.
  double energy = options.maximumIterations > 0
    ? evaluateObjective(target, V, dofs, &gradient, TangentKind::Exact, &pattern, partition)
    : evaluateObjective(target, V, dofs, nullptr, TangentKind::None, nullptr, partition);
  bool tangentAtV = true;
  bool refactorize = !options.reuseFactorization;
  // Norm of the last step when it was a full step on the factorized exact tangent, else NaN.
  double lastExactStep = std::numeric_limits<double>::quiet_NaN();
  while (result.iterations < options.maximumIterations)
  {
    if (options.keepGoing && result.iterations > 0 &&
      result.iterations % NewtonOptions::keepGoingInterval == 0 && !options.keepGoing())
    {
      result.status = NewtonStatus::Aborted;
      break;
    }
    bool iterativeStep =
      !refactorize && workspace.factorizationValid && !workspace.factorizationProjected;
    double solveError = 0.0;
    bool projected = false;
    if (iterativeStep)
    {
      // A preconditioner whose last step cost more than the average since its factorization is
      // renewed, unless its first solve already gives a step below the floor (the last step of
      // a solve often does).
      const double averageSolves =
        (options.factorizationCost + workspace.solvesSinceFactorization) /
        std::max(1, workspace.stepsSinceFactorization);
      ConjugateGradientOptions budget = iterative;
      if (workspace.lastStepSolves > averageSolves)
      {
        budget.maximumIterations = 0;
      }
      // A step whose predicted error would end the solve is worth the few more iterations
      // that get its error estimate there: they cost less than the confirming step.
      if (options.predictConvergence)
      {
        budget.finishTolerance = 0.5 * options.stepTolerance;
        budget.finishModel = workspace.convergence;
      }
      const ConjugateGradientResult solve =
        solveConjugateGradient(pattern.matrix, *workspace.factorization, -gradient, budget, step);
      result.conjugateGradientIterations += solve.iterations;
      iterativeStep = solve.converged && gradient.dot(step) < 0.0;
      solveError = solve.errorEstimate;
      workspace.lastStepSolves = solve.iterations + 1;
      workspace.solvesSinceFactorization += workspace.lastStepSolves;
      ++workspace.stepsSinceFactorization;
    }
    if (!iterativeStep)
    {
      if (!tangentAtV)
      {
        energy = evaluateObjective(target, V, dofs, &gradient, TangentKind::Exact, &pattern, partition);
      }
      projected = factorizeTangent(target, V, workspace);
      result.projectedIterations += projected ? 1 : 0;
      tangentAtV = false; // the factorization may have replaced it by the projected one
      ++result.factorizations;
      workspace.stepsSinceFactorization = 1;
      workspace.solvesSinceFactorization = 1;
      workspace.lastStepSolves = 1;
      step = -workspace.factorization->solve(pattern.matrix, gradient);
      // Exact (refined, where the factor is in single precision): a conjugate gradient attempt
      // given up before does not count.
      solveError = 0.0;
    }
    refactorize = !options.reuseFactorization;
    ++result.iterations;
    const double stepNorm = step.norm();
    result.stepNorms.push_back(stepNorm);
    if (!std::isfinite(stepNorm))
    {
      result.status = NewtonStatus::LineSearchFailed;
      break;
    }
    // Rounding makes W flat within a few ulps near the minimum: allow that much increase, and
    // where W changes only at noise level, accept a full step that halves the gradient (what a
    // quadratically converging step does).
    const double slack = 64.0 * std::numeric_limits<double>::epsilon() * std::abs(energy);
    const double slope = gradient.dot(step);
    // Two Newton steps in a row measure the quadratic convergence constant.
    if (std::isfinite(lastExactStep) && lastExactStep > 0.0 && !projected)
    {
      workspace.convergence.record(lastExactStep, stepNorm);
    }
    // A Newton step below tolerance leaves an error of its square; so does one whose predicted
    // error (ConvergenceModel) is well below it. A full step that would end the solve needs no
    // gradient at its end, unless the noise-level rule has to look at it; any other full step
    // brings the tangent along for the next step. The prediction is trusted only in a solve
    // that took no projected step: where the tangent was indefinite, W is far from quadratic
    // and a constant from convex frames predicts too little (letter frames so stopped moved up
    // to 2 x 10^4 times the tolerance when solved on; 324 times at most without them).
    const bool predictedConverged = options.predictConvergence &&
      result.projectedIterations == 0 &&
      workspace.convergence.errorAfter(stepNorm) + solveError < 0.5 * options.stepTolerance;
    const bool wouldConverge = stepNorm < options.stepTolerance || predictedConverged;
    // A predicted stop is confirmed by the next step the kept factorization gives, which needs
    // the gradient at the step's end (not the tangent).
    const bool confirming = predictedConverged && !(stepNorm < options.stepTolerance);
    double alpha = 1.0;
    double trialEnergy = energy;
    bool accepted = false;
    bool trialGradientKnown = false;
    bool trialTangentKnown = false;
    int halving = 0;
    for (; halving <= maximumHalvings && !accepted; ++halving, alpha *= 0.5)
    {
      applyStep(V, step, alpha, dofs, trial);
      if (countInvalidCells(trial, cells, target.minimumCornerArea) > 0)
      {
        continue;
      }
      trialGradientKnown = halving == 0 && (!wouldConverge || confirming);
      trialTangentKnown = halving == 0 && !wouldConverge;
      tangentAtV = tangentAtV && !trialTangentKnown;
      trialEnergy = evaluateObjective(target, trial, dofs,
        trialGradientKnown ? &trialGradient : nullptr,
        trialTangentKnown ? TangentKind::Exact : TangentKind::None, &pattern, partition);
      accepted = trialEnergy <= energy + armijo * alpha * slope + slack;
      if (!accepted && halving == 0 && std::abs(trialEnergy - energy) <= 1e-9 * std::abs(energy))
      {
        if (!trialGradientKnown)
        {
          evaluateObjective(target, trial, dofs, &trialGradient, TangentKind::None, nullptr, partition);
          trialGradientKnown = true;
        }
        accepted = trialGradient.norm() <= 0.5 * gradient.norm();
      }
      if (accepted)
      {
        break;
      }
    }
    if (!accepted && iterativeStep)
    {
      refactorize = true; // an inexact step, or a stale preconditioner: a fresh factorization
      continue;
    }
    if (!accepted)
    {
      // A step below tolerance that rounding keeps from decreasing W means we are there.
      result.status =
        stepNorm < options.stepTolerance ? NewtonStatus::Converged : NewtonStatus::LineSearchFailed;
      break;
    }
    // Near a saddle, a full step on the projected tangent moves little: the projection turns
    // the negative curvature that leads away from it into positive curvature, and such steps
    // escape by a few percent each. Longer steps along it (doubled while they lower W) save
    // some of them: 15 % of the Newton steps of the letter morphs (21,486 against 25,203
    // undoubled, with the half-size reflection of Energy.h).
    if (projected && halving == 0 && !wouldConverge)
    {
      for (double longer = 2.0; longer <= maximumExpansion; longer *= 2.0)
      {
        applyStep(V, step, longer, dofs, expanded);
        if (countInvalidCells(expanded, cells, target.minimumCornerArea) > 0)
        {
          break;
        }
        const double expandedEnergy =
          evaluateObjective(target, expanded, dofs, nullptr, TangentKind::None, nullptr, partition);
        if (!(expandedEnergy < trialEnergy))
        {
          break;
        }
        trial.swap(expanded);
        trialEnergy = expandedEnergy;
        trialTangentKnown = false; // known at the unit step only
      }
    }
    V.swap(trial);
    energy = trialEnergy;
    // Only a factorized step measures Newton's convergence: after an iterative one, the next
    // step also holds that solve's error.
    lastExactStep = halving == 0 && !projected && !iterativeStep
      ? stepNorm
      : std::numeric_limits<double>::quiet_NaN();
    // A shortened step leaves more than the predicted error: only a small one ends the solve.
    // A full one ends it when the prediction holds: the convergence constant, kept from earlier
    // iterates and solves, can be far too small for this one (letter frames so stopped moved up
    // to 324 times the tolerance when solved on), so the next step, as the factorization gives
    // it, must be below half the tolerance too (one solve; in 51 of 664 such stops on the
    // letter morphs it was not).
    const bool confirmed = !confirming || halving > 0 ||
      workspace.factorization->solveApproximately(trialGradient).norm() <
        0.5 * options.stepTolerance;
    if (stepNorm < options.stepTolerance || (wouldConverge && halving == 0 && confirmed))
    {
      result.status = NewtonStatus::Converged;
      break;
    }
    // The full step's gradient and tangent are at hand; after a shortened step they are
    // computed anew.
    if (halving == 0 && trialTangentKnown)
    {
      gradient.swap(trialGradient);
      tangentAtV = true;
    }
    else
    {
      energy = evaluateObjective(target, V, dofs, &gradient, TangentKind::Exact, &pattern, partition);
      tangentAtV = true;
    }
    // Short steps again and again: stuck against a cell about to invert. Give up so that the
    // caller can approach this target in smaller steps instead.
    shortSteps = alpha < shortStep ? shortSteps + 1 : 0;
    if (shortSteps == maximumShortSteps)
    {
      result.status = NewtonStatus::LineSearchFailed;
      break;
    }
  }
  result.residual = energy;
  return result;
}

bool pathSlope(const StrainTarget& target, const StrainTarget& ahead, double dt,
  NewtonWorkspace& workspace, const Points& V, Points& slope)
{
  const CellPartition* partition = &workspace.cellPartition;
  Eigen::VectorXd gradient;
  Eigen::VectorXd aheadGradient;
  evaluateObjective(
    target, V, workspace.dofs, &gradient, TangentKind::Exact, &workspace.pattern, partition);
  if (factorizeTangent(target, V, workspace) || !workspace.factorizationValid)
  {
    workspace.factorizationValid = false; // projected or shifted: not the tangent at V
    return false;
  }
  workspace.stepsSinceFactorization = 1;
  workspace.solvesSinceFactorization = 1;
  workspace.lastStepSolves = 1;
  evaluateObjective(
    ahead, V, workspace.dofs, &aheadGradient, TangentKind::None, nullptr, partition);
  applyStep(Points::Zero(V.rows(), 2),
    workspace.factorization->solve(workspace.pattern.matrix, aheadGradient - gradient), -1.0 / dt,
    workspace.dofs, slope);
  return true;
}
} // namespace strainmorph
