#pragma once
/// @file xdmf.hpp
/// @brief An XDMF 3 index over the HDF5 snapshots, so ParaView (its default reader, Xdmf3ReaderS),
/// VisIt and meshio open a run as a time series.
///
/// Layout of the index (docs/results.md shows it whole):
/// - a Domain with one `Information` per field naming its unit (`unit:pressure` = `100 GPa`) and,
///   for a multi-component field, its components (`components:velocity` = `x y`), then one
///   temporal collection;
/// - per snapshot a Uniform grid: `Time`, a Polyvertex topology of one vertex per particle whose
///   connectivity (0..N-1) is the dataset `/polyvertex` of a small HDF5 file shared by every
///   snapshot with that particle count (write_vertex_file), geometry "XY" from `/position`, and one
///   attribute per field reading the whole dataset: 1 component `Scalar`, 2 components `Vector`
///   (x, y), 3 components `Matrix` (the in-plane symmetric tensor xx, yy, xy: the only one is
///   `stress_deviator`; its hoop component is the scalar `stress_deviator_tt`).
/// Readers take a 2-component vector as is (ParaView: a 2-component point array; meshio: N×2).
/// Units are not repeated inside the attributes: meshio rejects any second child there.

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace inchm::io {

/// One dataset of a snapshot as the index lists it.
struct XdmfField {
  std::string name;
  int components = 1;    ///< 1 to 3
  std::string unit;      ///< as the dataset's HDF5 attribute "unit"
  bool integer = false;  ///< int32 (material, id, ...), else float64
};

/// One snapshot as the XDMF index describes it.
struct XdmfEntry {
  std::string h5_file;      ///< relative to the XDMF file, e.g. "fields/snapshot_000010.h5"
  std::string vertex_file;  ///< relative to the XDMF file: holds "/polyvertex" (0..particles-1)
  double time;
  std::size_t particles;
  std::vector<XdmfField> fields;  ///< "position" is the geometry and is not listed as an attribute
};

/// The component names of a field with @p components components: "" for 1, "x y" for 2,
/// "xx yy xy" for 3 (an in-plane symmetric tensor). Throws std::invalid_argument outside 1..3.
std::string xdmf_component_names(int components);

/// Write an XDMF 3 temporal collection with one Polyvertex grid per entry (layout above).
/// Written atomically (`<file>.tmp`, then rename). Throws std::runtime_error naming the path on
/// failure or on a field with components outside 1..3; nothing is written then.
void write_xdmf(const std::filesystem::path& xdmf_file, const std::vector<XdmfEntry>& entries);

/// Write the connectivity file of the Polyvertex topology: the int32 dataset "/polyvertex" holding
/// 0, 1, ..., @p particles - 1 (through write_snapshot, so atomic and with the standard attributes).
void write_vertex_file(const std::filesystem::path& file, std::size_t particles);

}  // namespace inchm::io
