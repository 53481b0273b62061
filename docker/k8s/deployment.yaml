# parapath_server on Kubernetes: 3 replicas with native gRPC probes on
# grpc.health.v1 (Kubernetes >= 1.24; GA in 1.27). Push the image built from
# docker/Dockerfile to your registry and set `image` (or use kustomize's
# images: in kustomization.yaml).
#
# Termination, in order (terminationGracePeriodSeconds counts from step 1):
#   1. the pod is marked Terminating and leaves the Services' endpoints; the
#      preStop hook sleeps 5 s, while kube-proxy, DNS and client-side
#      balancers catch up, and the server still serves everything;
#   2. SIGTERM: health turns NOT_SERVING (the readiness probe fails), the
#      server keeps serving for --drain-delay-ms (2 s), then refuses new calls
#      with UNAVAILABLE (clients retry them on another pod) and gives the calls
#      in flight up to --shutdown-grace-ms (20 s), then exits 0;
#   3. SIGKILL only if all that took longer than 30 s: 5 + 2 + 20 = 27 s < 30 s.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: parapath
  labels:
    app.kubernetes.io/name: parapath
spec:
  replicas: 3
  selector:
    matchLabels:
      app.kubernetes.io/name: parapath
  strategy:
    type: RollingUpdate
    rollingUpdate:
      maxSurge: 1
      maxUnavailable: 0
  template:
    metadata:
      labels:
        app.kubernetes.io/name: parapath
    spec:
      terminationGracePeriodSeconds: 30
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      affinity:
        podAntiAffinity:
          # Spread the replicas over nodes when there are enough of them.
          preferredDuringSchedulingIgnoredDuringExecution:
            - weight: 100
              podAffinityTerm:
                topologyKey: kubernetes.io/hostname
                labelSelector:
                  matchLabels:
                    app.kubernetes.io/name: parapath
      containers:
        - name: parapath
          image: parapath:0.1.0
          imagePullPolicy: IfNotPresent
          args:
            - --listen
            - 0.0.0.0:50051
            - --threads
            - "2"  # = limits.cpu
            - --drain-delay-ms
            - "2000"
            - --shutdown-grace-ms
            - "20000"
            - --log-level
            - info
          ports:
            - name: grpc
              containerPort: 50051
              protocol: TCP
          resources:
            requests:
              cpu: 500m
              memory: 256Mi
            limits:
              cpu: "2"
              memory: 1Gi
          # grpc.health.v1.Health/Check of "" (the whole server): SERVING
          # once listening, NOT_SERVING from SIGTERM on.
          readinessProbe:
            grpc:
              port: 50051
            periodSeconds: 2
            timeoutSeconds: 1
            failureThreshold: 2
            successThreshold: 1
          livenessProbe:
            grpc:
              port: 50051
            initialDelaySeconds: 5
            periodSeconds: 10
            timeoutSeconds: 2
            failureThreshold: 3
          lifecycle:
            preStop:
              exec:
                command: ["/bin/sleep", "5"]
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
