//! Files for other tools: grain polygons as plain text and DXF (for import into PFC), specimens and
//! test states as VTK PolyData (.vtp, for ParaView).

pub mod dxf;
pub mod grains;
pub mod names;
pub mod polygon_text;
pub mod table;
pub mod vtk;
