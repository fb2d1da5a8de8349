"""Vessel parameters, 6-DOF dynamics (thesis eq. 3.17-3.18), thrusters and power."""
