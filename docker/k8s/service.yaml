apiVersion: v1
kind: Service
metadata:
  name: waypath
  labels:
    app.kubernetes.io/name: waypath
spec:
  selector:
    app.kubernetes.io/name: waypath
  ports:
    - name: http
      port: 80
      targetPort: http
