//! swarmseg
