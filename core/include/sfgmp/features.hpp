#pragma once
/// \file features.hpp
/// \brief Approximate RBF-kernel feature maps phi(x) for Hilbert maps (Ramos & Ott, RSS 2015).
///
/// Three approximations of k(x, x') = exp(-gamma ||x - x'||^2) (the paper's Eq. (3)), one per
/// header:
///  - SparseFeatures (sparse_features.hpp): the RBF centred on a regular lattice, cut off below a
///    threshold, so that a query touches only the few tens of features near it; stored in hashed
///    blocks where data have been;
///  - RandomFourierFeatures (fourier_features.hpp, Rahimi & Recht 2008);
///  - NystromFeatures (nystrom_features.hpp, Williams & Seeger 2001), inducing points by k-means
///    or on a grid.
/// Each gives phi(x) and its Jacobian d phi / d x in closed form (feature_map.hpp).

#include "sfgmp/feature_map.hpp"
#include "sfgmp/fourier_features.hpp"
#include "sfgmp/nystrom_features.hpp"
#include "sfgmp/sparse_features.hpp"
