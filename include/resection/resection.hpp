#pragma once
/// \file resection.hpp
/// Umbrella header: photogrammetric space resection by the parametric method (collinearity
/// equations, Gauss–Markov model La = F(Xa)) with its precision. See README.md.

#include "batch.hpp"
#include "collinearity.hpp"
#include "conventions.hpp"
#include "distortion.hpp"
#include "gauss_newton.hpp"
#include "general_model.hpp"
#include "io.hpp"
#include "observations.hpp"
#include "orientation.hpp"
#include "outliers.hpp"
#include "precision.hpp"
#include "quality.hpp"
#include "rotation.hpp"
#include "simulation.hpp"
#include "solve.hpp"
#include "statistics.hpp"
#include "version.hpp"
