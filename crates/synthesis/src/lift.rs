//! Input lift curves over a whole revolution.
