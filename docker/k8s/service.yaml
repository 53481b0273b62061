# Two Services over the same pods:
#   parapath           a ClusterIP Service for clients behind an L7 proxy or
#                      service mesh. kube-proxy balances TCP connections, not
#                      calls: a gRPC client keeps one HTTP/2 connection, so
#                      without a proxy all its calls go to one pod.
#   parapath-headless  no cluster IP: DNS returns every ready pod's address,
#                      for client-side balancing, e.g. PlannerClient with the
#                      target dns:///parapath-headless.NAMESPACE.svc.cluster.local:50051
#                      and a round_robin service config (docs/deploy.md).
apiVersion: v1
kind: Service
metadata:
  name: parapath
  labels:
    app.kubernetes.io/name: parapath
spec:
  type: ClusterIP
  selector:
    app.kubernetes.io/name: parapath
  ports:
    - name: grpc
      port: 50051
      targetPort: grpc
      appProtocol: kubernetes.io/h2c
---
apiVersion: v1
kind: Service
metadata:
  name: parapath-headless
  labels:
    app.kubernetes.io/name: parapath
spec:
  clusterIP: None
  selector:
    app.kubernetes.io/name: parapath
  ports:
    - name: grpc
      port: 50051
      targetPort: grpc
      appProtocol: kubernetes.io/h2c
