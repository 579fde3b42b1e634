"""Traffic: the aircraft other than ours, as data and as pilots.

* ``trajair``        the TrajAir text format: read, write, validate
* ``track_labels``   arrival / departure / other, runway, entry or exit direction of a track
* ``pilot_model``    one pilot's route as legs, flown by a kinematic aircraft
* ``pattern_routes`` routes through the traffic pattern (AIM 4-3-3, AC 90-66C)
* ``separation``     the separation a pilot would not accept (the generator's rule)
* ``adsb_noise``     what an ADS-B receiver makes of a true flight
* ``generator``      scenes of several aircraft, a wind and a runway in use
* ``dataset``        a generated data set on disk (splits, manifest)
* ``compare``        how close generated traffic comes to the real tracks

Imports: the package face only (``sorts._core``, ``sorts.paths``); this is the
bottom layer, which the guidance maps are built from.
"""
