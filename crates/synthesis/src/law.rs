//! Motion laws (normalised rise).
