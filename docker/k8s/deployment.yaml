# waypath replicas: stateless, sharing the PostgreSQL database named in the Secret.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: waypath
  labels:
    app.kubernetes.io/name: waypath
spec:
  replicas: 2
  selector:
    matchLabels:
      app.kubernetes.io/name: waypath
  template:
    metadata:
      labels:
        app.kubernetes.io/name: waypath
    spec:
      terminationGracePeriodSeconds: 30
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
      containers:
        - name: waypath
          image: waypath:0.1.0
          ports:
            - name: http
              containerPort: 8000
          envFrom:
            - secretRef:
                name: waypath
          env:
            - name: WAYPATH_PLANNER_WORKERS
              value: "2"
            - name: WAYPATH_WORKER_MEMORY_MB
              value: "1536"
            - name: WAYPATH_SOLVE_TIMEOUT
              value: "20"
            - name: WAYPATH_DRAIN_TIMEOUT
              value: "10"
            - name: WAYPATH_ALLOWED_HOSTS
              value: '["waypath", "waypath.default.svc.cluster.local", "*.example.com"]'
          resources:
            requests:
              cpu: "2"
              memory: 2Gi
            limits:
              cpu: "2"
              memory: 4Gi
          readinessProbe:
            httpGet:
              path: /readyz
              port: http
            periodSeconds: 5
            failureThreshold: 2
          livenessProbe:
            httpGet:
              path: /livez
              port: http
            periodSeconds: 10
            failureThreshold: 3
          startupProbe:
            httpGet:
              path: /livez
              port: http
            periodSeconds: 2
            failureThreshold: 60
