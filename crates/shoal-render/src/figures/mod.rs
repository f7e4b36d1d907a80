//! The paper's figures, made from plain data (no physics types).
