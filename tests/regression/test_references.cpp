// Stored reference curves of three short runs (tests/reference/), compared sample by sample
// within each column's stated tolerance: a change of the physics shows as the numbers that
// moved. tools/update_references regenerates them.
#include <doctest/doctest.h>

#include "reference.hpp"

using namespace gransph::testing;

TEST_CASE("reference_rings_energy") { check_reference("rings_energy"); }
TEST_CASE("reference_plate_probes") { check_reference("plate_probes"); }
TEST_CASE("reference_point_path") { check_reference("point_path"); }
