/// \file bind_module.cpp
/// \brief The module sfgmp._core: registers every binding in dependency order. The public
/// package `sfgmp` (python/sfgmp/__init__.py) re-exports it.

#include "bind_common.hpp"
#include "bind_modules.hpp"

#ifndef SFGMP_VERSION
#define SFGMP_VERSION "unknown"
#endif

PYBIND11_MODULE(_core, m) {
  namespace py = pybind11;
  using namespace sfgmp::python;
  m.doc() = R"doc(sfgmp._core: the compiled part of the sfgmp package (use `import sfgmp`).

Stochastic functional gradient motion planning on continuous occupancy (Hilbert) maps
(Francis, Ott & Ramos, ICRA 2017).)doc";
  m.attr("__version__") = SFGMP_VERSION;
#ifdef SFGMP_HAVE_OMPL
  m.attr("HAVE_OMPL") = true;
#else
  m.attr("HAVE_OMPL") = false;
#endif
#ifdef SFGMP_HAVE_OCTOMAP
  m.attr("HAVE_OCTOMAP") = true;
#else
  m.attr("HAVE_OCTOMAP") = false;
#endif

  registerFormatError(m);
  m.def("closest_name", &sfgmp::closestName, py::arg("word"), py::arg("candidates"),
        "The candidate closest to a mistyped word, or '' when none is close (the rule of every "
        "'did you mean' of the CLI and the bindings).");
  m.def("did_you_mean", &sfgmp::didYouMean, py::arg("word"), py::arg("candidates"),
        py::arg("prefix") = "", "\" (did you mean 'NAME'?)\" for closest_name, or ''.");
  bindMemoryBudget(m);
  bindTypes(m);
  bindFeatures(m);
  bindOccupancyField(m);
  bindDataset(m);
  bindHilbertMap(m);
  bindClassificationMetrics(m);
  bindPathMetrics(m);
  bindIo(m);
  bindRender(m);
  bindPlannerStatus(m);
  bindGpPath(m);
  bindWorld(m);
  bindCostField(m);
  bindSfgmpPlanner(m);
  bindRkhsPlanner(m);
  bindSimulation(m);
  bindOmpl(m);
  bindComparison(m);
  bindOctomap(m);
}
