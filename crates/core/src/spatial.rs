//! Closest-point queries. (To be implemented.)
