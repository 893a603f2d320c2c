"""What the sensor errors do, analysed: the overlapping Allan deviation of a log and its fit
(allan, allan_fit, allan_log), and the covariance model of the manual's navigator that the
Monte Carlo is set beside (covariance)."""
