float32[] positions
