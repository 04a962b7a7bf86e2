- arm
, arm
- Œ- Œ