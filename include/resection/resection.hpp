#pragma once
/// \file resection.hpp
/// Umbrella header: photogrammetric space resection by the parametric method (collinearity
/// equations, Gauss–Markov model La = F(Xa)) with its precision and quality control. The
/// observation-file reader is not included (it needs <filesystem> and <fstream>): include
/// <resection/io.hpp> to read files. See README.md and docs/.

#include "batch.hpp"
#include "closed_form.hpp"
#include "collinearity.hpp"
#include "conventions.hpp"
#include "distortion.hpp"
#include "gauss_newton.hpp"
#include "observations.hpp"
#include "opencv_camera.hpp"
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
