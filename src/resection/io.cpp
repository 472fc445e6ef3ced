// The precompiled library (RESECTION_PRECOMPILED): the observation-file reader, P3P and the
// conversion of OpenCV's camera model (the library's non-template functions).
#include <resection/impl/io_inl.hpp>
#include <resection/impl/opencv_camera_inl.hpp>
#include <resection/impl/p3p_inl.hpp>
