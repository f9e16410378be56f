//! Repair. (To be implemented.)
