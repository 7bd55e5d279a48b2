#pragma once
/// \file bind_modules.hpp
/// \brief One function per bind_*.cpp, called in dependency order by the module (bind_module.cpp):
/// a class must be registered before a signature or a default value mentions it.

#include "sfgmp/features.hpp"

#include <pybind11/pybind11.h>

#include <string>

namespace sfgmp::python {

/// \brief Parses "kmeans" / "grid" (defined in bind_features.cpp; the C++ library has no parser).
NystromCentres nystromCentresFromString(const std::string& s);

/// \brief set_memory_budget, memory_budget, ResourceLimit (memory_budget.hpp).
void bindMemoryBudget(pybind11::module_& m);
/// \brief Box2D / Box3D (types.hpp).
void bindTypes(pybind11::module_& m);
/// \brief Feature maps (features.hpp).
void bindFeatures(pybind11::module_& m);
/// \brief The OccupancyField interface (occupancy_field.hpp).
void bindOccupancyField(pybind11::module_& m);
/// \brief Datasets and laser scans (dataset.hpp).
void bindDataset(pybind11::module_& m);
/// \brief HilbertMapOptions, HilbertMap2D / 3D (hilbert_map.hpp).
void bindHilbertMap(pybind11::module_& m);
/// \brief roc_auc, accuracy, mean_nll (classification_metrics.hpp).
void bindClassificationMetrics(pybind11::module_& m);
/// \brief evaluate_path and friends (path_metrics.hpp).
void bindPathMetrics(pybind11::module_& m);
/// \brief Map and dataset files, CARMEN logs, rendering (sfgmp/io/*.hpp).
void bindIo(pybind11::module_& m);
/// \brief Occupancy images and PNG files (sfgmp/io/render.hpp).
void bindRender(pybind11::module_& m);
/// \brief PlannerStatus, IterationRecord, PlannerResult (planner_status.hpp).
void bindPlannerStatus(pybind11::module_& m);
/// \brief GP paths (gp_path.hpp).
void bindGpPath(pybind11::module_& m);
/// \brief Simulated worlds (world.hpp).
void bindWorld(pybind11::module_& m);
/// \brief DistanceCostField (cost_field.hpp).
void bindCostField(pybind11::module_& m);
/// \brief GlobalPlannerOptions, GlobalPlanner (global_planner.hpp).
void bindGlobalPlanner(pybind11::module_& m);
/// \brief SfgmpOptions, SfgmpPlanner (sfgmp_planner.hpp).
void bindSfgmpPlanner(pybind11::module_& m);
/// \brief RkhsOptions, RkhsPlanner (rkhs_planner.hpp).
void bindRkhsPlanner(pybind11::module_& m);
/// \brief The §IV-A simulation study and its report (experiments/simulation.hpp).
void bindSimulation(pybind11::module_& m);
/// \brief The OMPL baselines (plugins/ompl); a no-op without the plugin.
void bindOmpl(pybind11::module_& m);
/// \brief Pairs files (io/csv.hpp); the SFGMP vs OMPL comparison (experiments/comparison.hpp)
/// with the OMPL plugin.
void bindComparison(pybind11::module_& m);
/// \brief The OctoMap importer (plugins/octomap_import); a no-op without the plugin.
void bindOctomap(pybind11::module_& m);

}  // namespace sfgmp::python
