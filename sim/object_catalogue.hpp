#pragma once
//! The object catalogue under its former names: it lives in protocol/object_catalogue.hpp (the
//! real-hand path plans its grasps from it without the simulation). sim/scene.hpp and older code
//! include this header and name its types in graspctl::sim.

#include "protocol/object_catalogue.hpp"

namespace graspctl::sim {

using graspctl::expected_object;
using graspctl::ObjectCatalogue;
using graspctl::ObjectModel;
using graspctl::ObjectPart;
using graspctl::Shape;

}  // namespace graspctl::sim
