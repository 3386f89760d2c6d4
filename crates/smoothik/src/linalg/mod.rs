//! Linear-algebra helpers: SVD and the inverse operators of thesis section 5
//! (pseudoinverse, damped, filtered, smooth filter, continuous inverse).
