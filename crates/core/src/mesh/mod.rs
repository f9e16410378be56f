//! The mesh core: triangle data, half-edge connectivity, ring clusters and global topology.
//!
//! [`TriMesh`] owns positions and faces; [`Connectivity`] is derived from the faces alone
//! (geometry-central's split of connectivity and geometry). Geometric quantities are methods
//! in [`crate::geometry`].

mod connectivity;
mod part;
mod ring;
mod topology;
mod trimesh;

pub use connectivity::{Connectivity, INVALID};
pub use part::Part;
pub use ring::{ClusterBuilder, RingCluster};
pub use topology::Components;
pub use trimesh::TriMesh;
