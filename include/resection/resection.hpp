#pragma once
/// \file resection.hpp
/// Umbrella header: photogrammetric space resection by the parametric method (collinearity
/// equations, Gauss–Markov model La = F(Xa)) with its precision and quality control, and the
/// camera models of computer vision. One header is left out, to keep what every file that
/// includes this one pays small: the observation-file reader (<resection/io.hpp>, which needs
/// <filesystem> and <fstream>). See README.md and docs/.

#include "batch.hpp"
#include "camera_models.hpp"
#include "closed_form.hpp"
#include "collinearity.hpp"
#include "conventions.hpp"
#include "distortion.hpp"
#include "gauss_newton.hpp"
#include "observations.hpp"
#include "orientation.hpp"
#include "outliers.hpp"
#include "parallel.hpp"
#include "precision.hpp"
#include "quality.hpp"
#include "rotation.hpp"
#include "simulation.hpp"
#include "solve.hpp"
#include "statistics.hpp"
#include "version.hpp"
