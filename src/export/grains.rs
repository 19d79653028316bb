//! Which grain polygons a PFC user gets: the grains clipped to the UCS outline that hold at least
//! one ball of the assembled specimen. A clipped grain with no ball (mostly slivers cut off by the
//! outline, smaller than a ball) has no counterpart in the model; it is dropped and listed in the
//! file header by id, so the files agree with the specimen's `grain` ids one for one.

use crate::geometry::Point;

/// A grain as exported: its id (index in the transformed tessellation, as in the specimen's `grain`
/// array and the VTK files), mineral index and clipped polygon [m].
#[derive(Debug, Clone, PartialEq)]
pub struct ExportGrain {
    /// Grain id.
    pub id: usize,
    /// Mineral index.
    pub mineral: u8,
    /// Counter-clockwise polygon [m].
    pub polygon: Vec<Point>,
}

/// Grains kept and the ids of those dropped because no ball's centre lies in them.
#[derive(Debug, Clone, PartialEq)]
pub struct GrainExport {
    /// Kept grains, by increasing id.
    pub kept: Vec<ExportGrain>,
    /// Dropped grain ids, increasing.
    pub dropped: Vec<usize>,
}

impl GrainExport {
    /// Split clipped grains `(id, mineral, polygon)` by whether any ball has their id.
    pub fn new(clipped: Vec<ExportGrain>, ball_grains: &[u32]) -> GrainExport {
        let mut holds = vec![false; clipped.iter().map(|g| g.id + 1).max().unwrap_or(0)];
        for &g in ball_grains {
            if let Some(h) = holds.get_mut(g as usize) {
                *h = true;
            }
        }
        let (kept, dropped): (Vec<_>, Vec<_>) = clipped.into_iter().partition(|g| holds[g.id]);
        GrainExport {
            kept,
            dropped: dropped.into_iter().map(|g| g.id).collect(),
        }
    }

    /// The header lines both formats carry (without comment markers).
    pub fn header(&self) -> Vec<String> {
        let ids: Vec<String> = self.dropped.iter().map(usize::to_string).collect();
        vec![
            "gbm2d grain polygons of the UCS specimen; coordinates in m, counter-clockwise".into(),
            "grain ids are those of the specimen's balls (VTK array grain)".into(),
            format!(
                "{} grains kept; {} dropped because no ball lies in them: {}",
                self.kept.len(),
                self.dropped.len(),
                if ids.is_empty() {
                    "none".to_string()
                } else {
                    ids.join(" ")
                }
            ),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grains_without_balls_are_dropped_and_listed() {
        let g = |id| ExportGrain {
            id,
            mineral: 0,
            polygon: vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]],
        };
        let e = GrainExport::new(vec![g(1), g(4), g(7)], &[4, 4, 1, 9]);
        assert_eq!(e.kept.iter().map(|g| g.id).collect::<Vec<_>>(), [1, 4]);
        assert_eq!(e.dropped, [7]);
        assert!(e.header()[2].ends_with("dropped because no ball lies in them: 7"));
    }
}
