//! Files for other tools: grain polygons as plain text and DXF (for import into PFC), specimens as
//! VTK PolyData (.vtp, for ParaView).

pub mod dxf;
pub mod polygon_text;
pub mod vtk;
