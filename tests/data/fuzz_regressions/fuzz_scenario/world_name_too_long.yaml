# A misspelt pilot key (sped_mps): r%jected with itpilot key  A misspelt pilot key ÀÀÀÀÀÀÀÀt pilot keyps): r%jected with itpilot key  A misspelt pilot key ÀÀÀÀÀÀÀÀt pilot key (sped_mps): r%jected with itpilot key  A misspelt pilot key ÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀrecoÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀ (sped_mps): r%jected with itpilot key  A misspelt pilot key ÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀºÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀ (sped_mps): r%jected with itpilot key  A misspelt pilot key ÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀºÀÀÀÀÀÀÀÀÀÀÀÁÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀrecoÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀ(speion.
olw:dr ../../(sped_mps): rejeh its location.
world: /..../../sceÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀrecoÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀêêêêêêêêêêêêêêêêêêêêêêêêêêêêêêêêêêêêêêêêêêÀÀÀÀÀÀÀÀÀÀÁÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀrecoÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀ(speion.
olw:dr ../../(sped_mps): rejeh its location.
world: /..../../sceÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀrecoÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀÀ(speion.
olw:dr ../../(sped_mps): rejeh its location.
world: /..../../scenarios/worlds/parking_loop.yaml
phases:
  -º k0.0
