#include "NewtonSolver.h"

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

/// Assembles and factorizes a positive definite tangent at V: the exact one when it is,
/// else the projected one, shifted if need be. Returns whether projection was used.
bool factorizeTangent(const StrainTarget& target, const Points& V, NewtonWorkspace& workspace,
  Eigen::VectorXd& gradient, double& energy)
{
  energy = evaluateObjective(
    target, V, workspace.dofs, &gradient, TangentKind::Exact, &workspace.pattern);
  if (factorizePositiveDefinite(workspace))
  {
    return false;
  }
  evaluateObjective(target, V, workspace.dofs, nullptr, TangentKind::Projected, &workspace.pattern);
  double meanDiagonal = workspace.pattern.matrix.diagonal().cwiseAbs().mean();
  double shift = 1e-12 * (meanDiagonal > 0.0 ? meanDiagonal : 1.0);
  while (!factorizePositiveDefinite(workspace) && std::isfinite(shift))
  {
    shiftDiagonal(workspace.pattern, shift);
    shift *= 100.0;
  }
  return true;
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
} // namespace

NewtonWorkspace makeNewtonWorkspace(
  const Cells& cells, Eigen::Index vertexCount, const std::vector<int>& fixedDofs)
{
  NewtonWorkspace workspace;
  workspace.dofs = makeDofMap(vertexCount, fixedDofs);
  workspace.pattern = analyseTangentPattern(cells, workspace.dofs);
  workspace.factorization = std::make_unique<SparseCholesky>();
  return workspace;
}

NewtonResult solveNewton(const StrainTarget& target, const NewtonOptions& options,
  NewtonWorkspace& workspace, Points& V)
{
  constexpr double armijo = 1e-4;
  constexpr int maximumHalvings = 40;
  constexpr double shortStep = 1.0 / 64.0;
  constexpr int maximumShortSteps = 5;
  constexpr double fastContraction = 1e-2;
  int shortSteps = 0;
  const Cells& cells = target.geometry->cells;
  NewtonResult result;
  Eigen::VectorXd gradient;
  Eigen::VectorXd trialGradient;
  Points trial;
  // The first step factorizes, which evaluates W and its gradient at V as well.
  bool refactorize = true;
  double energy =
    options.maximumIterations > 0 ? 0.0 : evaluateObjective(target, V, workspace.dofs, nullptr);
  double previousStepNorm = std::numeric_limits<double>::infinity();
  while (result.iterations < options.maximumIterations)
  {
    const bool freshStep = refactorize;
    if (refactorize)
    {
      result.projectedIterations += factorizeTangent(target, V, workspace, gradient, energy) ? 1 : 0;
      ++result.factorizations;
    }
    const Eigen::VectorXd step = -workspace.factorization->solve(gradient);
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
    // A Newton step below tolerance leaves an error of its square; a step with a kept
    // factorization leaves about its contraction times itself, so it ends the solve only when
    // that contraction is as small (else a fresh step follows). A full step that would end the
    // solve needs no gradient at its end, unless the noise-level rule has to look at it.
    const bool fastEnough = freshStep || stepNorm <= fastContraction * previousStepNorm;
    const bool wouldConverge = stepNorm < options.stepTolerance && fastEnough;
    double alpha = 1.0;
    double trialEnergy = energy;
    bool accepted = false;
    bool trialGradientKnown = false;
    int halving = 0;
    for (; halving <= maximumHalvings && !accepted; ++halving, alpha *= 0.5)
    {
      applyStep(V, step, alpha, workspace.dofs, trial);
      if (countInvalidCells(trial, cells, target.minimumCornerArea) > 0)
      {
        continue;
      }
      trialGradientKnown = halving == 0 && !wouldConverge;
      trialEnergy = evaluateObjective(
        target, trial, workspace.dofs, trialGradientKnown ? &trialGradient : nullptr);
      accepted = trialEnergy <= energy + armijo * alpha * slope + slack;
      if (!accepted && halving == 0 && std::abs(trialEnergy - energy) <= 1e-9 * std::abs(energy))
      {
        if (!trialGradientKnown)
        {
          evaluateObjective(target, trial, workspace.dofs, &trialGradient);
          trialGradientKnown = true;
        }
        accepted = trialGradient.norm() <= 0.5 * gradient.norm();
      }
      if (accepted)
      {
        break;
      }
    }
    if (!accepted && !freshStep)
    {
      refactorize = true; // a kept factorization that no longer leads anywhere: a fresh one
      continue;
    }
    if (!accepted)
    {
      // A step below tolerance that rounding keeps from decreasing W means we are there.
      result.status =
        stepNorm < options.stepTolerance ? NewtonStatus::Converged : NewtonStatus::LineSearchFailed;
      break;
    }
    V.swap(trial);
    energy = trialEnergy;
    if (wouldConverge)
    {
      result.status = NewtonStatus::Converged;
      break;
    }
    // The full step's gradient is at hand; after a shortened step it is computed anew.
    if (halving == 0 && trialGradientKnown)
    {
      gradient.swap(trialGradient);
    }
    else
    {
      energy = evaluateObjective(target, V, workspace.dofs, &gradient);
    }
    const bool slowTail = !fastEnough && stepNorm < options.stepTolerance;
    refactorize = !options.reuseFactorization || halving > 0 || slowTail ||
      stepNorm > options.maximumContraction * previousStepNorm;
    previousStepNorm = stepNorm;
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
} // namespace strainmorph
