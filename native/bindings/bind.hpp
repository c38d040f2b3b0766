// One registration function per layer; module.cpp calls them all.
#pragma once

#include <pybind11/pybind11.h>

namespace rotkit::bind {
void bind_math(pybind11::module_& m);
void bind_quat(pybind11::module_& m);
void bind_interp(pybind11::module_& m);
void bind_arc(pybind11::module_& m);
void bind_euler(pybind11::module_& m);
void bind_dualquat(pybind11::module_& m);
void bind_screw(pybind11::module_& m);
void bind_geometry(pybind11::module_& m);
void bind_subdiv(pybind11::module_& m);
void bind_anim(pybind11::module_& m);
void bind_sequence(pybind11::module_& m);
void bind_overlay(pybind11::module_& m);
void bind_inertia(pybind11::module_& m);
void bind_qtangent(pybind11::module_& m);
void bind_spin(pybind11::module_& m);
void bind_orientation_map(pybind11::module_& m);
}  // namespace rotkit::bind
