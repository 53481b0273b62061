# Voluntary disruptions (node drains, cluster upgrades) take at most one
# replica of the three at a time.
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: parapath
  labels:
    app.kubernetes.io/name: parapath
spec:
  maxUnavailable: 1
  selector:
    matchLabels:
      app.kubernetes.io/name: parapath
