# Winds of random self-play scenarios (self_play.launch random_wind:=true):
# each episode draws one from its seed, from a random stream of its own, so
# its aircraft are those of the same episode in calm air (paired runs). The
# runway in use follows from the wind (config/airport.yaml,
# runway_use.calm_wind_kt). Directions are compass degrees the wind blows
# from, in the map frame (x east, y north). Not a climatology of KBTP: a
# spread of the light-to-moderate winds a light single flies a pattern in.
random_wind:
  calm_share: 0.25          # episodes in calm air
  speed_kt: [5.0, 15.0]     # otherwise a speed uniform in this range ...
  from_deg: [0.0, 360.0]    # ... from a direction uniform in this range
  gust_share: 0.3           # windy episodes that also gust ...
  gust_kt: 5.0              # ... this strong (standard deviation of each horizontal gust component)
