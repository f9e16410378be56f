//! Surface regions by kriging (placeholder until written).
