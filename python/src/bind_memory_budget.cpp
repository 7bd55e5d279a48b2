/// \file bind_memory_budget.cpp
/// \brief Bindings of memory_budget.hpp: the process-wide memory budget and ResourceLimit.

#include "bind_common.hpp"
#include "bind_modules.hpp"

#include "sfgmp/memory_budget.hpp"

namespace sfgmp::python {

namespace {

PyObject* resourceLimit = nullptr;  // sfgmp.ResourceLimit; owned by the module (never freed)

std::uint64_t toBytes(py::handle size) {
  if (size.is_none()) return 0;
  if (py::isinstance<py::str>(size))
    return parseByteSize(py::cast<std::string>(size), "set_memory_budget(size)");
  if (py::isinstance<py::bool_>(size) || !py::isinstance<py::int_>(size))
    throw py::type_error("set_memory_budget(size): size must be an int (bytes), a str such as "
                         "'2G' or '50%', or None, got " +
                         py::cast<std::string>(py::str(py::type::of(size).attr("__name__"))));
  const auto bytes = py::cast<long long>(size);
  if (bytes < 0)
    throw py::value_error("set_memory_budget(size): size must be >= 0, got " +
                          std::to_string(bytes));
  return static_cast<std::uint64_t>(bytes);
}

}  // namespace

void bindMemoryBudget(py::module_& m) {
  // Both a ValueError (bad input, like every other) and a MemoryError (what it prevents).
  py::object bases = py::make_tuple(py::handle(PyExc_ValueError), py::handle(PyExc_MemoryError));
  resourceLimit = PyErr_NewExceptionWithDoc(
      "sfgmp._core.ResourceLimit",
      "A size read from a file or an option would need more memory than the budget "
      "(set_memory_budget); the message names the input, the size and the budget. A subclass "
      "of ValueError and of MemoryError.",
      bases.ptr(), nullptr);
  if (!resourceLimit) throw py::error_already_set();
  m.add_object("ResourceLimit", py::handle(resourceLimit));
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ResourceLimit& e) {
      PyErr_SetString(resourceLimit, e.what());
    }
  });

  m.def(
      "set_memory_budget",
      [](py::handle size) { setMemoryBudget(toBytes(size)); }, py::arg("size"),
      R"doc(Sets the process-wide memory budget.

Every size read from a file (maps, datasets, logs, OctoMaps) or an option (feature counts, grid
spacings) is checked against it before anything that large is allocated; what would not fit
raises ResourceLimit naming the input, the memory it would need and the budget, instead of
ending in MemoryError or the out-of-memory killer. The same budget as the CLI's --max-memory.

Parameters
----------
size : int, str or None
    Bytes (int), a size with a unit ('6G', '512M', '1.5GiB', powers of 1024) or a share of the
    machine's memory ('50%'); None or 0 restores the default (the environment variable
    SFGMP_MAX_MEMORY when set, else half of the machine's memory).

Raises
------
ValueError
    On a malformed size.
)doc");
  m.def(
      "memory_budget", [] { return memoryBudget(); },
      "The current memory budget in bytes (see set_memory_budget).");
}

}  // namespace sfgmp::python
