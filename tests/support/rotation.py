"""M = R(kappa) R(phi) R(omega) written out (object -> image), for the test generators and
checks in Python; independent of the library."""
import math


def rotation(o, p, k):
    """The rotation matrix (list of rows) of omega, phi, kappa [rad]."""
    co, so, cp, sp, ck, sk = math.cos(o), math.sin(o), math.cos(p), math.sin(p), math.cos(k), math.sin(k)
    return [[cp * ck, co * sk + so * sp * ck, so * sk - co * sp * ck],
            [-cp * sk, co * ck - so * sp * sk, so * ck + co * sp * sk],
            [sp, -so * cp, co * cp]]
