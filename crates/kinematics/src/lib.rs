//! hvvt-kinematics
